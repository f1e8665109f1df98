#include "lidar_completion/ros/subscriber_drops.h"

#include <ros/network.h>
#include <ros/this_node.h>
#include <ros/xmlrpc_manager.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <xmlrpcpp/XmlRpcException.h>

#include <algorithm>

namespace lidar_completion {
namespace {

using XmlRpc::XmlRpcValue;

bool isArray(const XmlRpcValue& v) {
  return v.getType() == XmlRpcValue::TypeArray;
}

/// The subscriber statistics of a getBusStats reply: [[topic, [[id, bytes, messages, drops, 0],
/// ...]], ...]. roscpp 1.15 answers [publish, subscribe] (its callback overwrites the status code
/// with the statistics and the service list with an empty value); the documented form is
/// [code, message, [publish, subscribe, service]]. Both are accepted. The publisher list has
/// entries of the same shape (its fourth field counts messages sent), so only the position tells
/// them apart.
XmlRpcValue subscriberStats(XmlRpcValue& reply) {
  if (!isArray(reply) || reply.size() < 2)
    return XmlRpcValue();
  if (reply[0].getType() == XmlRpcValue::TypeInt) {
    if (reply.size() < 3 || !isArray(reply[2]) || reply[2].size() < 2)
      return XmlRpcValue();
    return reply[2][1];
  }
  return reply[1];
}

bool isConnectionStats(XmlRpcValue& connection) {
  return isArray(connection) && connection.size() >= 4 &&
         connection[0].getType() == XmlRpcValue::TypeInt &&
         connection[3].getType() == XmlRpcValue::TypeInt;
}

}  // namespace

SubscriberDrops::SubscriberDrops(std::vector<std::string> topics) : topics_(std::move(topics)) {}

std::uint64_t SubscriberDrops::total() const {
  std::uint64_t sum = 0;
  for (const auto& [key, drops] : per_connection_)
    sum += drops;
  return sum;
}

void SubscriberDrops::readConnections(XmlRpc::XmlRpcValue& list) {
  for (int i = 0; i < list.size(); ++i) {
    XmlRpcValue& entry = list[i];
    if (!isArray(entry) || entry.size() < 2 || entry[0].getType() != XmlRpcValue::TypeString ||
        !isArray(entry[1]))
      continue;
    const std::string topic = entry[0];
    if (std::find(topics_.begin(), topics_.end(), topic) == topics_.end())
      continue;
    for (int c = 0; c < entry[1].size(); ++c) {
      XmlRpcValue& connection = entry[1][c];
      if (!isConnectionStats(connection))
        continue;
      const int drops = connection[3];
      std::uint64_t& kept = per_connection_[{topic, static_cast<int>(connection[0])}];
      kept = std::max<std::uint64_t>(kept, static_cast<std::uint64_t>(std::max(drops, 0)));
    }
  }
}

std::uint64_t SubscriberDrops::poll(std::string* error) {
  std::string host;
  std::uint32_t port = 0;
  if (!ros::network::splitURI(ros::XMLRPCManager::instance()->getServerURI(), host, port)) {
    if (error)
      *error = "this node has no XML-RPC server URI yet";
    return total();
  }
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpcValue args, reply;
  args[0] = ros::this_node::getName();
  if (!client.execute("getBusStats", args, reply) || client.isFault()) {
    if (error)
      *error = "getBusStats to " + host + ":" + std::to_string(port) + " failed";
    return total();
  }
  try {
    XmlRpcValue subscribers = subscriberStats(reply);
    if (!isArray(subscribers)) {
      if (error)
        *error = "getBusStats answered in an unknown layout";
      return total();
    }
    readConnections(subscribers);
  } catch (const XmlRpc::XmlRpcException& e) {
    if (error)
      *error = "getBusStats answered in an unknown layout: " + e.getMessage();
  }
  return total();
}

}  // namespace lidar_completion
