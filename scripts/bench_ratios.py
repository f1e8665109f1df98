"""Prints the ratios of docs/BENCHMARKS.md from one Google Benchmark JSON file."""
import json
import sys


def main(path):
    runs = json.load(open(path))["benchmarks"]
    ms = {r["name"].replace("/real_time", ""): r["real_time"] for r in runs}

    def get(prefix, size):
        for name, value in ms.items():
            if name.startswith(prefix) and name.replace("/iterations:3", "").endswith(size):
                return value
        return None

    print(f"{'size':<22}{'engine 2T':>11}{'engine 1T':>11}{'scaling':>9}{'plain nf 1T':>13}"
          f"{'PCL 1T':>10}{'cdist 2T':>10}{'vs nf':>8}{'vs PCL':>8}{'vs cdist':>10}")
    for size in ["B:1/N:2048/M:2048", "B:1/N:2048/M:16384", "B:16/N:2048/M:16384"]:
        e2, e1 = get("BM_Engine/threads2", size), get("BM_Engine/threads1", size)
        nf, pcl, cd = get("BM_PlainNanoflann", size), get("BM_PclKdTreeLoop", size), get("BM_TorchCdist", size)

        def ratio(a, b):
            return f"{a / b:.1f}x" if a and b else "-"

        def fmt(v):
            return f"{v:.2f}" if v is not None else "-"

        print(f"{size:<22}{fmt(e2):>11}{fmt(e1):>11}{ratio(e1, e2):>9}{fmt(nf):>13}{fmt(pcl):>10}"
              f"{fmt(cd):>10}{ratio(nf, e2):>8}{ratio(pcl, e2):>8}{ratio(cd, e2):>10}")
    l1 = get("BM_LossForwardBackward/cd_l1", "B:16/N:2048/M:16384")
    for loss in ["landau", "hyper_cd"]:
        v = get(f"BM_LossForwardBackward/{loss}", "B:16/N:2048/M:16384")
        if v and l1:
            print(f"{loss} forward+backward / cd_l1 forward+backward (16x2048x16384): "
                  f"{v:.1f} ms / {l1:.1f} ms = {v / l1:.3f}x")


if __name__ == "__main__":
    main(sys.argv[1])
