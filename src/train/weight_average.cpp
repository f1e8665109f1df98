#include "weight_average.h"

#include <torch/torch.h>

#include <stdexcept>
#include <string>

namespace lidar_completion {

void WeightAverage::add(const std::vector<torch::Tensor>& parameters) {
  torch::NoGradGuard no_grad;
  if (count_ == 0) {
    mean_.clear();
    for (const torch::Tensor& p : parameters)
      mean_.push_back(p.detach().to(torch::kDouble).clone());
    count_ = 1;
    return;
  }
  if (mean_.size() != parameters.size())
    throw std::logic_error("weight average: the network's parameters changed between snapshots");
  ++count_;
  for (std::size_t i = 0; i < parameters.size(); ++i)
    mean_[i].add_((parameters[i].detach().to(torch::kDouble) - mean_[i]) /
                  static_cast<double>(count_));
}

void WeightAverage::swapInto(const std::vector<torch::Tensor>& parameters) {
  if (count_ == 0 || mean_.size() != parameters.size())
    throw std::logic_error("weight average: no snapshot of these parameters to swap in");
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const torch::Tensor current = parameters[i].detach().to(torch::kDouble).clone();
    parameters[i].copy_(mean_[i]);
    mean_[i] = current;
  }
}

void WeightAverage::save(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive average;
  average.write("count", torch::tensor(static_cast<std::int64_t>(count_)));
  for (std::size_t i = 0; i < mean_.size(); ++i)
    average.write("p" + std::to_string(i), mean_[i]);
  archive.write("weight_average", average);
}

void WeightAverage::load(torch::serialize::InputArchive& archive) {
  mean_.clear();
  count_ = 0;
  torch::serialize::InputArchive average;
  torch::Tensor count;
  if (!archive.try_read("weight_average", average) || !average.try_read("count", count))
    return;
  for (std::int64_t i = 0;; ++i) {
    torch::Tensor mean;
    if (!average.try_read("p" + std::to_string(i), mean))
      break;
    mean_.push_back(mean);
  }
  count_ = count.item<std::int64_t>();
  if (count_ > 0 && mean_.empty())
    throw std::runtime_error("checkpoint: a weight average of " + std::to_string(count_) +
                             " snapshots without its tensors (a corrupt checkpoint)");
}

}  // namespace lidar_completion
