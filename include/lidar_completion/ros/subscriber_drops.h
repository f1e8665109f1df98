#pragma once
/// Messages that roscpp dropped from this process's subscriber queues before any callback saw
/// them. roscpp counts them per publisher connection (a full subscriber queue drops its oldest
/// message) but exposes the counts only through the node's XML-RPC `getBusStats`, so this asks
/// the process's own XML-RPC server. In a nodelet manager, subscriptions of several nodelets to
/// one topic share roscpp's queue and so its count.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace XmlRpc {
class XmlRpcValue;
}

namespace lidar_completion {

class SubscriberDrops {
 public:
  /// `topics`: resolved topic names (ros::Subscriber::getTopic()).
  explicit SubscriberDrops(std::vector<std::string> topics);
  /// Asks getBusStats and returns the drops on the topics since the subscriptions started,
  /// connections that have closed included (their last count is kept). On a failed call: the last
  /// total, and `error` (if given) says why.
  std::uint64_t poll(std::string* error = nullptr);
  std::uint64_t total() const;

 private:
  /// Keeps the drops of the connections on `topics_` from the subscriber statistics.
  void readConnections(XmlRpc::XmlRpcValue& list);
  std::vector<std::string> topics_;
  std::map<std::pair<std::string, int>, std::uint64_t> per_connection_;  ///< (topic, id) -> drops
};

}  // namespace lidar_completion
