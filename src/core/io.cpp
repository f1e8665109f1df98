// PCD and PLY reading and writing. A reader of our own rather than PCL's: PCL's PCDReader
// crashes (SIGSEGV) on some malformed files, and a perception node must survive those with a
// message that names the file and the problem.
#include "lidar_completion/core/io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace lidar_completion {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw PointCloudIoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) {
    throw PointCloudIoError(path + ": is a directory, expected a .pcd or .ply file");
  }
  // A FIFO, a device (a link to /dev/zero) or a socket would block or never end.
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw PointCloudIoError(path + ": not a regular file (a device, FIFO or socket is not read)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw PointCloudIoError(path + ": cannot open for reading (permissions?)");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty())
    throw PointCloudIoError(path + ": file is empty");
  return bytes;
}

/// a * b, or a PointCloudIoError naming the file when the product of header counts overflows.
std::uint64_t checkedProduct(std::uint64_t a, std::uint64_t b, const std::string& path,
                             const char* what) {
  std::uint64_t product = 0;
  if (__builtin_mul_overflow(a, b, &product)) {
    throw PointCloudIoError(path + ": malformed header: " + what + " overflows (" +
                            std::to_string(a) + " x " + std::to_string(b) + ")");
  }
  return product;
}

/// Refuses a header that claims more points than the file can hold, before anything is allocated.
void requirePointsFit(std::uint64_t points, std::uint64_t bytes_per_point, std::uint64_t available,
                      const std::string& path, const std::string& kind) {
  if (bytes_per_point == 0 || points > available / bytes_per_point) {
    throw PointCloudIoError(
        path + ": truncated " + kind + " data (the header claims " + std::to_string(points) +
        " points; " + std::to_string(available) + " bytes of data hold at most " +
        std::to_string(bytes_per_point ? available / bytes_per_point : 0) + ")");
  }
}

/// Reads header lines one at a time, keeping the byte offset of the data that follows.
class HeaderReader {
 public:
  HeaderReader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  bool next(std::string& line) {
    if (pos_ >= bytes_.size())
      return false;
    const std::size_t end = bytes_.find('\n', pos_);
    const std::size_t stop = end == std::string::npos ? bytes_.size() : end;
    line = bytes_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    pos_ = end == std::string::npos ? bytes_.size() : end + 1;
    ++line_;
    return true;
  }
  std::size_t offset() const { return pos_; }
  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw PointCloudIoError(path_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  const std::string& bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;)
    words.push_back(w);
  return words;
}

bool parseUnsigned(const std::string& text, std::uint64_t& value) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return false;
  if (text.size() > 18)
    return false;
  value = std::stoull(text);
  return true;
}

double readFloat(const char* p, std::size_t size) {
  if (size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

/// LZF decompression (the format of PCD's binary_compressed). Returns false on corrupt input.
bool lzfDecompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                   std::size_t out_size) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::uint8_t* op = out;
  std::uint8_t* const out_end = out + out_size;
  while (ip < in_end) {
    std::size_t ctrl = *ip++;
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      ++ctrl;
      if (op + ctrl > out_end || ip + ctrl > in_end)
        return false;
      std::memcpy(op, ip, ctrl);
      op += ctrl;
      ip += ctrl;
    } else {  // a back reference
      std::size_t len = ctrl >> 5;
      if (ip >= in_end)
        return false;
      if (len == 7) {
        len += *ip++;
        if (ip >= in_end)
          return false;
      }
      const std::size_t back = ((ctrl & 0x1f) << 8) + *ip++ + 1;
      len += 2;
      if (back > static_cast<std::size_t>(op - out) || op + len > out_end)
        return false;
      const std::uint8_t* ref = op - back;
      for (std::size_t i = 0; i < len; ++i)
        *op++ = *ref++;  // may overlap: byte by byte
    }
  }
  return op == out_end;
}

PointCloud readPcd(const std::string& path) {
  const std::string bytes = readWholeFile(path);
  HeaderReader header(bytes, path);
  std::vector<std::string> fields, types;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  std::string data_kind;
  std::string line;
  while (header.next(line)) {
    const auto words = splitWords(line);
    if (words.empty() || words[0][0] == '#')
      continue;
    const std::string& key = words[0];
    auto numbers = [&](std::vector<std::uint64_t>& out) {
      out.clear();
      for (std::size_t i = 1; i < words.size(); ++i) {
        std::uint64_t v;
        if (!parseUnsigned(words[i], v))
          header.fail(key + ": '" + words[i] + "' is not a count");
        out.push_back(v);
      }
    };
    auto single = [&](std::uint64_t& out) {
      if (words.size() != 2 || !parseUnsigned(words[1], out))
        header.fail(key + " needs one count");
    };
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      fields.assign(words.begin() + 1, words.end());
    } else if (key == "SIZE") {
      numbers(sizes);
    } else if (key == "TYPE") {
      types.assign(words.begin() + 1, words.end());
    } else if (key == "COUNT") {
      numbers(counts);
    } else if (key == "WIDTH") {
      single(width);
      have_width = true;
    } else if (key == "HEIGHT") {
      single(height);
    } else if (key == "POINTS") {
      single(points);
      have_points = true;
    } else if (key == "DATA") {
      if (words.size() != 2)
        header.fail("DATA needs one of ascii, binary, binary_compressed");
      data_kind = words[1];
      break;
    } else {
      header.fail("unknown PCD header key '" + key + "' (is this a PCD file?)");
    }
  }
  if (data_kind.empty())
    throw PointCloudIoError(path + ": malformed PCD header: no DATA line");
  if (fields.empty())
    throw PointCloudIoError(path + ": malformed PCD header: no FIELDS line");
  if (counts.empty())
    counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() ||
      counts.size() != fields.size()) {
    throw PointCloudIoError(path +
                            ": malformed PCD header: FIELDS, SIZE, TYPE and COUNT differ "
                            "in length");
  }
  if (!have_points && !have_width) {
    throw PointCloudIoError(path + ": malformed PCD header: no POINTS or WIDTH");
  }
  if (!have_points)
    points = checkedProduct(width, height, path, "WIDTH x HEIGHT");
  if (have_width && checkedProduct(width, height, path, "WIDTH x HEIGHT") != points) {
    throw PointCloudIoError(path + ": malformed PCD header: WIDTH x HEIGHT != POINTS");
  }
  // Field layout within a record.
  std::vector<std::size_t> offsets(fields.size());
  std::size_t point_step = 0;
  for (std::size_t f = 0; f < fields.size(); ++f) {
    if (sizes[f] != 1 && sizes[f] != 2 && sizes[f] != 4 && sizes[f] != 8) {
      throw PointCloudIoError(path + ": field '" + fields[f] + "' has size " +
                              std::to_string(sizes[f]) + " (need 1, 2, 4 or 8)");
    }
    if (counts[f] == 0 || counts[f] > 1 << 16) {
      throw PointCloudIoError(path + ": field '" + fields[f] + "' has a bad COUNT");
    }
    offsets[f] = point_step;
    point_step += sizes[f] * counts[f];
    if (point_step > (1u << 30))
      throw PointCloudIoError(path + ": malformed PCD header: a point record over 1 GiB");
  }
  int xyz[3] = {-1, -1, -1};
  const char* axis[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    for (std::size_t f = 0; f < fields.size(); ++f) {
      if (fields[f] == axis[c])
        xyz[c] = static_cast<int>(f);
    }
    if (xyz[c] < 0)
      throw PointCloudIoError(path + ": no '" + axis[c] + "' field (need x, y and z)");
    const auto f = static_cast<std::size_t>(xyz[c]);
    if (types[f] != "F" || (sizes[f] != 4 && sizes[f] != 8)) {
      throw PointCloudIoError(path + ": field '" + std::string(axis[c]) +
                              "' must be FLOAT32 or FLOAT64 (PCD type F, size 4 or 8)");
    }
  }
  const std::size_t data_start = header.offset();
  const std::size_t available = bytes.size() - data_start;
  // Before the allocation: an ascii point needs at least "0 0 0\n", binary data its records.
  if (data_kind == "ascii") {
    requirePointsFit(points, 6, available, path, "ascii");
  } else if (data_kind == "binary") {
    requirePointsFit(points, point_step, available, path, "binary");
  } else if (data_kind == "binary_compressed") {
    // An LZF back reference of 3 bytes expands to at most 264: no block expands beyond 132x.
    const std::uint64_t raw = checkedProduct(points, point_step, path, "POINTS x record size");
    if (raw / 132 > available) {
      requirePointsFit(points, point_step, 132 * static_cast<std::uint64_t>(available), path,
                       "compressed");
    }
  } else {
    // Refused here, before the allocation: no size check above applies to an unknown kind (a
    // fuzzing run found WIDTH 6e14 with DATA 'L' allocating petabytes).
    throw PointCloudIoError(path + ": unknown DATA '" + data_kind +
                            "' (expected ascii, binary or binary_compressed)");
  }
  const std::size_t n = static_cast<std::size_t>(points);
  PointCloud cloud(n);
  if (data_kind == "ascii") {
    std::size_t column_of[3];
    for (int c = 0; c < 3; ++c) {
      std::size_t column = 0;
      for (std::size_t f = 0; f < static_cast<std::size_t>(xyz[c]); ++f)
        column += counts[f];
      column_of[c] = column;
    }
    std::size_t read = 0;
    while (read < n && header.next(line)) {
      const auto words = splitWords(line);
      if (words.empty())
        continue;
      for (int c = 0; c < 3; ++c) {
        if (column_of[c] >= words.size())
          header.fail("too few values on a point line");
        const std::string& w = words[column_of[c]];
        char* end = nullptr;
        const double v = std::strtod(w.c_str(), &end);
        if (end != w.c_str() + w.size())
          header.fail("'" + w + "' is not a number");
        cloud[read][c] = v;
      }
      ++read;
    }
    if (read < n) {
      throw PointCloudIoError(path + ": truncated ascii data (" + std::to_string(read) + " of " +
                              std::to_string(n) + " points)");
    }
  } else if (data_kind == "binary") {
    const std::size_t need = n * point_step;
    if (bytes.size() - data_start < need) {
      throw PointCloudIoError(path + ": truncated binary data (" +
                              std::to_string(bytes.size() - data_start) + " of " +
                              std::to_string(need) + " bytes)");
    }
    const char* base = bytes.data() + data_start;
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        const auto f = static_cast<std::size_t>(xyz[c]);
        cloud[i][c] = readFloat(base + i * point_step + offsets[f], sizes[f]);
      }
    }
  } else if (data_kind == "binary_compressed") {
    if (bytes.size() - data_start < 8)
      throw PointCloudIoError(path + ": truncated compressed data");
    std::uint32_t compressed = 0, uncompressed = 0;
    std::memcpy(&compressed, bytes.data() + data_start, 4);
    std::memcpy(&uncompressed, bytes.data() + data_start + 4, 4);
    if (uncompressed != n * point_step) {
      throw PointCloudIoError(path + ": compressed block holds " + std::to_string(uncompressed) +
                              " bytes, the header implies " + std::to_string(n * point_step));
    }
    if (bytes.size() - data_start - 8 < compressed) {
      throw PointCloudIoError(path + ": truncated compressed data (" +
                              std::to_string(bytes.size() - data_start - 8) + " of " +
                              std::to_string(compressed) + " bytes)");
    }
    std::vector<std::uint8_t> plain(uncompressed);
    if (n > 0 &&
        !lzfDecompress(reinterpret_cast<const std::uint8_t*>(bytes.data() + data_start + 8),
                       compressed, plain.data(), plain.size())) {
      throw PointCloudIoError(path + ": corrupt compressed data (LZF)");
    }
    // binary_compressed stores fields one after another (all x, then all y, ...).
    for (int c = 0; c < 3; ++c) {
      const auto f = static_cast<std::size_t>(xyz[c]);
      const std::size_t field_start = offsets[f] * n;
      const std::size_t stride = sizes[f] * counts[f];
      for (std::size_t i = 0; i < n; ++i) {
        cloud[i][c] = readFloat(
            reinterpret_cast<const char*>(plain.data()) + field_start + i * stride, sizes[f]);
      }
    }
  }
  return cloud;
}

std::size_t plyTypeSize(const std::string& type) {
  static const std::pair<const char*, std::size_t> table[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : table) {
    if (type == name)
      return size;
  }
  return 0;
}

bool plyIsFloat(const std::string& type) {
  return type == "float" || type == "float32" || type == "double" || type == "float64";
}

PointCloud readPly(const std::string& path) {
  const std::string bytes = readWholeFile(path);
  HeaderReader header(bytes, path);
  std::string line;
  if (!header.next(line) || line != "ply") {
    throw PointCloudIoError(path + ": not a PLY file (first line is not 'ply')");
  }
  struct Property {
    std::string name, type;
    bool list = false;
  };
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;
  };
  std::vector<Element> elements;
  std::string format;
  bool ended = false;
  while (header.next(line)) {
    const auto words = splitWords(line);
    if (words.empty())
      continue;
    if (words[0] == "comment" || words[0] == "obj_info")
      continue;
    if (words[0] == "format") {
      if (words.size() < 2)
        header.fail("format needs a kind");
      format = words[1];
    } else if (words[0] == "element") {
      std::uint64_t count;
      if (words.size() != 3 || !parseUnsigned(words[2], count))
        header.fail("bad element line");
      elements.push_back({words[1], count, {}});
    } else if (words[0] == "property") {
      if (elements.empty())
        header.fail("property before any element");
      if (words.size() == 5 && words[1] == "list") {
        elements.back().properties.push_back({words[4], words[3], true});
      } else if (words.size() == 3) {
        if (plyTypeSize(words[1]) == 0)
          header.fail("unknown property type '" + words[1] + "'");
        elements.back().properties.push_back({words[2], words[1], false});
      } else {
        header.fail("bad property line");
      }
    } else if (words[0] == "end_header") {
      ended = true;
      break;
    } else {
      header.fail("unknown PLY header keyword '" + words[0] + "'");
    }
  }
  if (!ended)
    throw PointCloudIoError(path + ": malformed PLY header: no end_header");
  if (format != "ascii" && format != "binary_little_endian") {
    throw PointCloudIoError(path + ": PLY format '" + format +
                            "' is not supported (ascii or binary_little_endian)");
  }
  std::size_t vertex_element = elements.size();
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (elements[e].name == "vertex") {
      vertex_element = e;
      break;
    }
  }
  if (vertex_element == elements.size())
    throw PointCloudIoError(path + ": no 'vertex' element");
  const Element& vertex = elements[vertex_element];
  int xyz[3] = {-1, -1, -1};
  const char* axis[3] = {"x", "y", "z"};
  for (std::size_t p = 0; p < vertex.properties.size(); ++p) {
    if (vertex.properties[p].list) {
      throw PointCloudIoError(path + ": list property in the vertex element is not supported");
    }
    for (int c = 0; c < 3; ++c) {
      if (vertex.properties[p].name == axis[c])
        xyz[c] = static_cast<int>(p);
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (xyz[c] < 0)
      throw PointCloudIoError(path + ": no '" + axis[c] + "' property (need x, y and z)");
    if (!plyIsFloat(vertex.properties[static_cast<std::size_t>(xyz[c])].type)) {
      throw PointCloudIoError(path + ": property '" + std::string(axis[c]) +
                              "' must be float or double");
    }
  }
  const std::size_t n = static_cast<std::size_t>(vertex.count);
  std::size_t vertex_step = 0;
  for (const auto& p : vertex.properties)
    vertex_step += plyTypeSize(p.type);
  // Before the allocation: an ascii vertex needs at least "0 0 0\n", a binary one its record.
  requirePointsFit(vertex.count, format == "ascii" ? 6 : std::max<std::size_t>(1, vertex_step),
                   bytes.size() - std::min(bytes.size(), header.offset()), path,
                   format == "ascii" ? "ascii" : "binary");
  PointCloud cloud(n);
  if (format == "ascii") {
    std::uint64_t skip = 0;  // lines of the elements before the vertices
    for (std::size_t e = 0; e < vertex_element; ++e)
      skip += elements[e].count;
    for (std::uint64_t i = 0; i < skip; ++i) {
      if (!header.next(line))
        throw PointCloudIoError(path + ": truncated PLY data");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!header.next(line)) {
        throw PointCloudIoError(path + ": truncated ascii data (" + std::to_string(i) + " of " +
                                std::to_string(n) + " vertices)");
      }
      const auto words = splitWords(line);
      if (words.size() < vertex.properties.size())
        header.fail("too few values on a vertex line");
      for (int c = 0; c < 3; ++c) {
        const std::string& w = words[static_cast<std::size_t>(xyz[c])];
        char* end = nullptr;
        cloud[i][c] = std::strtod(w.c_str(), &end);
        if (end != w.c_str() + w.size())
          header.fail("'" + w + "' is not a number");
      }
    }
  } else {
    for (std::size_t e = 0; e < vertex_element; ++e) {
      for (const auto& p : elements[e].properties) {
        if (p.list) {
          throw PointCloudIoError(path +
                                  ": binary PLY with list properties before the vertices "
                                  "is not supported");
        }
      }
    }
    std::size_t skip = 0, step = 0;
    for (std::size_t e = 0; e < vertex_element; ++e) {
      std::size_t s = 0;
      for (const auto& p : elements[e].properties)
        s += plyTypeSize(p.type);
      skip += checkedProduct(s, elements[e].count, path, "element size x count");
      if (skip > bytes.size())
        throw PointCloudIoError(path + ": truncated PLY data (elements before the vertices)");
    }
    std::vector<std::size_t> offsets;
    for (const auto& p : vertex.properties) {
      offsets.push_back(step);
      step += plyTypeSize(p.type);
    }
    const std::size_t start = header.offset() + skip;
    if (bytes.size() < start || bytes.size() - start < n * step) {
      throw PointCloudIoError(path + ": truncated binary data (need " + std::to_string(n * step) +
                              " bytes of vertices)");
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        const auto p = static_cast<std::size_t>(xyz[c]);
        cloud[i][c] = readFloat(bytes.data() + start + i * step + offsets[p],
                                plyTypeSize(vertex.properties[p].type));
      }
    }
  }
  return cloud;
}

}  // namespace

PointCloud loadPointCloud(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd")
    return readPcd(path);
  if (ext == ".ply")
    return readPly(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw PointCloudIoError(path + ": is a directory, expected a .pcd or .ply file");
  }
  throw PointCloudIoError(path + ": unknown extension '" + ext + "' (expected .pcd or .ply)");
}

namespace {

void checkExtraField(const std::string& path, const PointCloud& cloud, const ExtraField* extra) {
  if (!extra)
    return;
  const bool name_ok =
      !extra->name.empty() && std::all_of(extra->name.begin(), extra->name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
  if (!name_ok)
    throw PointCloudIoError(path + ": bad field name '" + extra->name + "'");
  if (extra->values.size() != cloud.size()) {
    throw PointCloudIoError(path + ": field " + extra->name + " has " +
                            std::to_string(extra->values.size()) + " values for " +
                            std::to_string(cloud.size()) + " points");
  }
}

void writeHeader(std::ostream& out, const std::string& ext, std::size_t n, bool ascii,
                 const ExtraField* extra) {
  if (ext == ".pcd") {
    out << "# .PCD v0.7 - Point Cloud Data file format (lidar_completion)\nVERSION 0.7\n"
        << "FIELDS x y z" << (extra ? " " + extra->name : "") << "\nSIZE 4 4 4"
        << (extra ? " 4" : "") << "\nTYPE F F F" << (extra ? " F" : "") << "\nCOUNT 1 1 1"
        << (extra ? " 1" : "") << "\nWIDTH " << n << "\nHEIGHT 1\n"
        << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA " << (ascii ? "ascii" : "binary")
        << "\n";
  } else {
    out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
        << "comment lidar_completion\nelement vertex " << n << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << (extra ? "property float " + extra->name + "\n" : "") << "end_header\n";
  }
}

}  // namespace

void savePointCloud(const std::string& path, const PointCloud& cloud, bool ascii,
                    const ExtraField* extra) {
  if (cloud.empty())
    throw PointCloudIoError(path + ": refusing to write an empty cloud");
  const std::string ext = lowerExtension(path);
  if (ext != ".pcd" && ext != ".ply") {
    throw PointCloudIoError(path + ": unknown extension '" + ext + "' (expected .pcd or .ply)");
  }
  checkExtraField(path, cloud, extra);
  std::ofstream out(path, std::ios::binary);
  if (!out)
    throw PointCloudIoError(path + ": cannot open for writing");
  writeHeader(out, ext, cloud.size(), ascii, extra);
  const std::size_t stride = extra ? 4 : 3;
  std::vector<float> data;
  data.reserve(stride * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      data.push_back(static_cast<float>(cloud[i][c]));
    if (extra)
      data.push_back(extra->values[i]);
  }
  if (ascii) {
    out.precision(9);
    for (std::size_t k = 0; k < data.size(); ++k)
      out << data[k] << ((k + 1) % stride == 0 ? '\n' : ' ');
  } else {
    out.write(reinterpret_cast<const char*>(data.data()),
              static_cast<std::streamsize>(data.size() * sizeof(float)));
  }
  if (!out)
    throw PointCloudIoError(path + ": write failed (disk full?)");
}

PointCloud dropZeroPadding(const PointCloud& cloud) {
  PointCloud kept;
  kept.reserve(cloud.size());
  for (const auto& p : cloud) {
    if (!(p.x() == 0.0 && p.y() == 0.0 && p.z() == 0.0))
      kept.push_back(p);
  }
  return kept;
}

}  // namespace lidar_completion
