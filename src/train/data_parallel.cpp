#include "data_parallel.h"

#include <torch/csrc/distributed/c10d/PrefixStore.hpp>
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <chrono>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lidar_completion {
namespace {

std::vector<std::uint8_t> bytes(const std::string& s) {
  return {s.begin(), s.end()};
}
std::string text(const std::vector<std::uint8_t>& b) {
  return {b.begin(), b.end()};
}

std::chrono::milliseconds millis(double seconds) {
  return std::chrono::milliseconds(static_cast<long long>(seconds * 1e3));
}

std::string secondsText(double s) {
  std::ostringstream out;
  out << s << " s";
  return out.str();
}

std::string where(const DistributedConfig& c) {
  return c.master_addr + ":" + std::to_string(c.master_port);
}

/// Every rank's key `prefix<r>` present within the timeout, or an error naming the missing ranks.
void waitForRanks(c10d::Store& store, const DistributedConfig& c, const std::string& prefix,
                  const std::string& what) {
  std::vector<std::string> keys;
  for (int r = 0; r < c.world_size; ++r)
    keys.push_back(prefix + std::to_string(r));
  try {
    store.wait(keys, millis(c.timeout_s));
  } catch (const std::exception&) {
    std::string missing;
    for (int r = 0; r < c.world_size; ++r) {
      if (!store.check({keys[static_cast<std::size_t>(r)]}))
        missing += (missing.empty() ? "" : ", ") + std::to_string(r);
    }
    throw std::runtime_error("distributed: rank(s) " + missing + " " + what + " within " +
                             secondsText(c.timeout_s) + " (store " + where(c) + ", " +
                             std::to_string(c.world_size) + " ranks expected)");
  }
}

/// One configuration for all: each rank compares its digest with rank 0's, and rank 0 with
/// everyone's. Every rank says it has compared before rank 0 goes on (or refuses, and with it the
/// store goes), so that each refused rank reads its reason first.
void checkSameConfiguration(c10d::Store& store, const DistributedConfig& c) {
  const std::string lead = text(store.get("joined/0"));
  std::string refusal;
  for (int r = 0; r < c.world_size; ++r) {
    if (c.rank != 0 && r != c.rank)
      continue;
    const std::string theirs = text(store.get("joined/" + std::to_string(r)));
    if (theirs != lead && refusal.empty()) {
      refusal = "distributed: rank " + std::to_string(r) +
                "'s configuration differs from rank 0's (digest " + theirs.substr(0, 12) + " vs " +
                lead.substr(0, 12) +
                "): every rank must train with the same config file and options";
    }
  }
  store.set("checked/" + std::to_string(c.rank), bytes(refusal.empty() ? "ok" : "refused"));
  if (c.rank == 0)
    waitForRanks(store, c, "checked/", "did not check the configuration");
  if (!refusal.empty())
    throw std::runtime_error(refusal);
}

std::shared_ptr<::gloo::transport::Device> glooDevice(const DistributedConfig& c) {
  // Loopback runs bind to loopback; across machines, GLOO_SOCKET_IFNAME picks the interface
  // (as for torchrun), else the address this host's name resolves to.
  if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"))
    return c10d::ProcessGroupGloo::createDeviceForInterface(interface);
  if (c.master_addr == "127.0.0.1" || c.master_addr == "localhost")
    return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

/// An integer environment variable, or `fallback` when unset; malformed: an error naming it.
int environmentInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v)
    return fallback;
  char* end = nullptr;
  const long parsed = std::strtol(v, &end, 10);
  if (*end != '\0' || parsed < 0 || parsed > std::numeric_limits<int>::max())
    throw std::invalid_argument(std::string(name) + "='" + v + "' is not a non-negative integer");
  return static_cast<int>(parsed);
}

}  // namespace

void DistributedConfig::validate() const {
  if (world_size < 1 || world_size > 1024)
    throw std::invalid_argument("distributed: world size must be in [1, 1024], got " +
                                std::to_string(world_size));
  if (rank < 0 || rank >= world_size)
    throw std::invalid_argument("distributed: rank must be in [0, " +
                                std::to_string(world_size - 1) + "], got " + std::to_string(rank));
  if (master_port < 1 || master_port > 65535)
    throw std::invalid_argument("distributed: master port must be in [1, 65535], got " +
                                std::to_string(master_port));
  if (master_addr.empty())
    throw std::invalid_argument("distributed: the master address is empty");
  if (!(timeout_s > 0) || timeout_s > 86400)
    throw std::invalid_argument("distributed: the timeout must be in (0, 86400] s");
}

DistributedConfig DistributedConfig::fromEnvironment() {
  DistributedConfig c;
  c.world_size = environmentInt("WORLD_SIZE", c.world_size);
  c.rank = environmentInt("RANK", c.rank);
  if (const char* addr = std::getenv("MASTER_ADDR"); addr && *addr)
    c.master_addr = addr;
  c.master_port = environmentInt("MASTER_PORT", c.master_port);
  return c;
}

DataParallel::DataParallel(const DistributedConfig& config) : config_(config) {
  config_.validate();
  const DistributedConfig& c = config_;
  c10d::TCPStoreOptions options;
  options.port = static_cast<std::uint16_t>(c.master_port);
  options.isServer = c.rank == 0;
  options.waitWorkers = false;  // the ranks are counted below, by name
  options.timeout = millis(c.timeout_s);
  try {
    store_ = c10::make_intrusive<c10d::TCPStore>(c.master_addr, options);
  } catch (const std::exception& e) {
    throw std::runtime_error(
        "distributed: rank " + std::to_string(c.rank) +
        (c.rank == 0 ? " cannot serve the rendezvous store on port " + std::to_string(c.master_port)
                     : " cannot reach rank 0's rendezvous store at " + where(c) + " within " +
                           secondsText(c.timeout_s) + " (is rank 0 running?)") +
        ": " + e.what());
  }
  store_->set("joined/" + std::to_string(c.rank), bytes(c.config_digest));
  waitForRanks(*store_, c, "joined/", "did not join");
  checkSameConfiguration(*store_, c);
  auto gloo = c10d::ProcessGroupGloo::Options::create(millis(c.timeout_s));
  gloo->devices.push_back(glooDevice(c));
  try {
    group_ = c10::make_intrusive<c10d::ProcessGroupGloo>(
        c10::make_intrusive<c10d::PrefixStore>("gloo", store_), c.rank, c.world_size, gloo);
  } catch (const std::exception& e) {
    throw std::runtime_error("distributed: rank " + std::to_string(c.rank) +
                             ": the Gloo process group did not form: " + e.what());
  }
}

DataParallel::~DataParallel() = default;

void DataParallel::broadcastParameters(const std::vector<torch::Tensor>& parameters) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> parts;
  for (const auto& p : parameters)
    parts.push_back(p.detach().reshape(-1));
  std::vector<torch::Tensor> flat{torch::cat(parts, 0)};
  group_->broadcast(flat)->wait();
  std::int64_t offset = 0;
  for (const auto& p : parameters) {
    p.detach().copy_(flat[0].narrow(0, offset, p.numel()).view_as(p));
    offset += p.numel();
  }
}

long long DataParallel::broadcastValue(long long value) {
  std::vector<torch::Tensor> t{torch::full({1}, static_cast<std::int64_t>(value), torch::kLong)};
  group_->broadcast(t)->wait();
  return t[0].item<std::int64_t>();
}

void DataParallel::averageGradients(const std::vector<torch::Tensor>& parameters,
                                    std::vector<double>& scalars, long long step) {
  torch::NoGradGuard no_grad;
  const double inv = 1.0 / static_cast<double>(config_.world_size);
  try {
    std::vector<torch::Tensor> values{torch::tensor(scalars, torch::kDouble)};
    auto scalar_work = group_->allreduce(values);
    if (config_.flat_bucket) {
      std::vector<torch::Tensor> parts;
      for (const auto& p : parameters) {
        parts.push_back(p.grad().defined() ? p.grad().reshape(-1)
                                           : torch::zeros({p.numel()}, p.options()));
      }
      std::vector<torch::Tensor> flat{torch::cat(parts, 0)};
      group_->allreduce(flat)->wait();
      std::int64_t offset = 0;
      for (const auto& p : parameters) {
        if (p.grad().defined())
          p.mutable_grad().copy_(flat[0].narrow(0, offset, p.numel()).view_as(p)).mul_(inv);
        offset += p.numel();
      }
    } else {
      std::vector<c10::intrusive_ptr<c10d::Work>> works;
      std::vector<std::vector<torch::Tensor>> one(parameters.size());
      for (std::size_t i = 0; i < parameters.size(); ++i) {
        if (!parameters[i].grad().defined())
          continue;
        one[i] = {parameters[i].mutable_grad()};
        works.push_back(group_->allreduce(one[i]));
      }
      for (auto& w : works)
        w->wait();
      for (const auto& p : parameters) {
        if (p.grad().defined())
          p.mutable_grad().mul_(inv);
      }
    }
    scalar_work->wait();
    for (std::size_t i = 0; i < scalars.size(); ++i)
      scalars[i] = values[0][static_cast<std::int64_t>(i)].item<double>() * inv;
  } catch (const std::exception& e) {
    throw std::runtime_error(describeFailure(step, e.what()));
  }
}

void DataParallel::heartbeat(long long step) {
  store_->set("step/" + std::to_string(config_.rank), bytes(std::to_string(step)));
}

std::string DataParallel::describeFailure(long long step, const std::string& what) const {
  std::string who;
  try {
    long long lowest = std::numeric_limits<long long>::max();
    int stopped = -1;
    for (int r = 0; r < config_.world_size; ++r) {
      if (r == config_.rank)
        continue;  // this rank is alive: it is the one reporting
      const std::string key = "step/" + std::to_string(r);
      const long long reached = store_->check({key}) ? std::stoll(text(store_->get(key))) : -1;
      if (reached < lowest)
        lowest = reached, stopped = r;
    }
    who = "rank " + std::to_string(stopped) + " stopped first (last at step " +
          std::to_string(lowest) + "; it died, stalled or failed)";
  } catch (const std::exception&) {
    who = "rank 0's store at " + where(config_) + " is unreachable (rank 0 died?)";
  }
  return "distributed: rank " + std::to_string(config_.rank) + " at step " + std::to_string(step) +
         ": an all-reduce failed within " + secondsText(config_.timeout_s) + ": " + who + " (" +
         what.substr(0, 200) + ")";
}

}  // namespace lidar_completion
