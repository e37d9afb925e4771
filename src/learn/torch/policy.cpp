#include "learn/torch/policy.h"

#include <cmath>
#include <limits>
#include <vector>

#include "learn/features.h"

namespace nctd::learn {

namespace {

// B x n x d -> B x heads x n x d/heads
torch::Tensor split_heads(const torch::Tensor& x, int heads) {
  const auto b = x.size(0), n = x.size(1), d = x.size(2);
  return x.view({b, n, heads, d / heads}).transpose(1, 2);
}
// The inverse.
torch::Tensor merge_heads(const torch::Tensor& x) {
  const auto b = x.size(0), heads = x.size(1), n = x.size(2), dk = x.size(3);
  return x.transpose(1, 2).contiguous().view({b, n, heads * dk});
}

}  // namespace

EncoderLayerImpl::EncoderLayerImpl(int d_h, int heads, int ff_hidden, bool pair_bias) : heads_(heads) {
  if (pair_bias) pair_bias_ = register_parameter("pair_bias", torch::zeros({heads}));
  q_ = register_module("q", torch::nn::Linear(torch::nn::LinearOptions(d_h, d_h).bias(false)));
  k_ = register_module("k", torch::nn::Linear(torch::nn::LinearOptions(d_h, d_h).bias(false)));
  v_ = register_module("v", torch::nn::Linear(torch::nn::LinearOptions(d_h, d_h).bias(false)));
  out_ = register_module("out", torch::nn::Linear(d_h, d_h));
  ff1_ = register_module("ff1", torch::nn::Linear(d_h, ff_hidden));
  ff2_ = register_module("ff2", torch::nn::Linear(ff_hidden, d_h));
  norm1_ = register_module("norm1", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d_h})));
  norm2_ = register_module("norm2", torch::nn::LayerNorm(torch::nn::LayerNormOptions({d_h})));
}

torch::Tensor EncoderLayerImpl::forward(const torch::Tensor& h, const std::function<bool()>& stop,
                                        int64_t block_entries, const torch::Tensor& incompatible) {
  const auto q = split_heads(q_(h), heads_), k = split_heads(k_(h), heads_), v = split_heads(v_(h), heads_);
  const double scale = 1.0 / std::sqrt(static_cast<double>(q.size(3)));
  const bool biased = pair_bias_.defined();
  TORCH_CHECK(!biased || (incompatible.defined() && incompatible.dim() == 3), "pair bias: B x n x n pairs needed");
  // Query rows r .. r + count: each row's softmax is its own, so blocks are exact.
  const auto attend = [&](const torch::Tensor& rows, int64_t r) {
    torch::Tensor logits = torch::matmul(rows, k.transpose(2, 3)) * scale;  // B x heads x count x n
    if (biased) logits = logits + pair_bias_.view({1, -1, 1, 1}) * incompatible.narrow(1, r, rows.size(2)).unsqueeze(1);
    return torch::matmul(torch::softmax(logits, -1), v);
  };
  const int64_t n = q.size(2);
  const int64_t rows = std::max<int64_t>(1, block_entries / std::max<int64_t>(1, q.size(0) * q.size(1) * n));
  torch::Tensor heads;
  if (rows >= n) {
    heads = attend(q, 0);
  } else {
    std::vector<torch::Tensor> blocks;
    for (int64_t r = 0; r < n; r += rows) {
      if (stop && stop()) return {};
      blocks.push_back(attend(q.narrow(2, r, std::min(rows, n - r)), r));
    }
    heads = torch::cat(blocks, 2);
  }
  const auto mixed = norm1_(h + out_(merge_heads(heads)));
  return norm2_(mixed + ff2_(torch::relu(ff1_(mixed))));
}

PolicyImpl::PolicyImpl(const PolicyConfig& config) : config_(config) {
  TORCH_CHECK(config.d_h % config.heads == 0, "d_h must be a multiple of the number of heads");
  const int d = config.d_h;
  embed_ = register_module("embed", torch::nn::Linear(config.input_width(), d));
  layers_ = register_module("layers", torch::nn::ModuleList());
  TORCH_CHECK(config.state_width >= 1 && config.state_width <= DecodeContext::kSize, "state_width out of range");
  for (int l = 0; l < config.layers; ++l)
    layers_->push_back(EncoderLayer(d, config.heads, config.ff_hidden, config.inc_all));
  context1_ = register_module("context1", torch::nn::Linear(config.context_width(), d));
  context2_ = register_module("context2", torch::nn::Linear(d, d));
  glimpse_q_ = register_module("glimpse_q", torch::nn::Linear(torch::nn::LinearOptions(d, d).bias(false)));
  glimpse_k_ = register_module("glimpse_k", torch::nn::Linear(torch::nn::LinearOptions(d, d).bias(false)));
  glimpse_v_ = register_module("glimpse_v", torch::nn::Linear(torch::nn::LinearOptions(d, d).bias(false)));
  glimpse_out_ = register_module("glimpse_out", torch::nn::Linear(torch::nn::LinearOptions(d, d).bias(false)));
  logit_k_ = register_module("logit_k", torch::nn::Linear(torch::nn::LinearOptions(d, d).bias(false)));
}

Encoded PolicyImpl::encode(const torch::Tensor& inputs, const std::function<bool()>& stop,
                           const torch::Tensor& incompatible) {
  TORCH_CHECK(inputs.dim() == 3 && inputs.size(2) == config_.input_width(), "policy inputs: B x (N+1) x ",
              config_.input_width(), " expected");
  TORCH_CHECK(!config_.inc_all || (incompatible.defined() && incompatible.size(1) == inputs.size(1) &&
                                   incompatible.size(2) == inputs.size(1)),
              "a policy with inc_all needs the B x (N+1) x (N+1) incompatible pairs");
  torch::Tensor h = embed_(inputs);
  for (const auto& layer : *layers_) {
    if (stop && stop()) return {};
    h = layer->as<EncoderLayer>()->forward(h, stop, EncoderLayerImpl::kAttentionBlockEntries, incompatible);
    if (!h.defined()) return {};
  }
  if (stop && stop()) return {};
  Encoded e;
  e.nodes = h;
  e.graph = h.mean(1);
  e.glimpse_k = split_heads(glimpse_k_(h), config_.heads);
  e.glimpse_v = split_heads(glimpse_v_(h), config_.heads);
  e.logit_k = logit_k_(h);
  return e;
}

torch::Tensor PolicyImpl::log_probs(const Encoded& e, const torch::Tensor& last, const torch::Tensor& state,
                                    const torch::Tensor& inc_board, const torch::Tensor& allowed) {
  const auto b = e.nodes.size(0), d = e.nodes.size(2);
  const auto h_last = e.nodes.index({torch::arange(b), last});  // B x d_h
  torch::Tensor board = inc_board;
  if (config_.inc_all) {  // the mean embedding of the blocked users (B x d_h); zeros when none is
    const auto count = inc_board.sum(1, true).clamp_min(1);
    board = torch::bmm(inc_board.unsqueeze(1), e.nodes).squeeze(1) / count;
  }
  const auto context = torch::cat({e.graph, h_last, state, board}, 1);
  const auto query = context2_(torch::relu(context1_(context)));  // FF(h_c)
  // Glimpse: one query per day over the nodes it may choose.
  const auto q = glimpse_q_(query).view({b, config_.heads, 1, d / config_.heads});
  const double glimpse_scale = 1.0 / std::sqrt(static_cast<double>(d / config_.heads));
  auto compat = torch::matmul(q, e.glimpse_k.transpose(2, 3)) * glimpse_scale;  // B x heads x 1 x (N+1)
  const auto blocked = allowed.logical_not();
  compat = compat.masked_fill(blocked.view({b, 1, 1, -1}), -std::numeric_limits<float>::infinity());
  const auto glimpse = glimpse_out_(torch::matmul(torch::softmax(compat, -1), e.glimpse_v).view({b, d}));
  // Logits in [-C, C], masked.
  auto u = torch::matmul(e.logit_k, glimpse.unsqueeze(2)).squeeze(2) / std::sqrt(static_cast<double>(d));
  u = config_.clip * torch::tanh(u);
  u = u.masked_fill(blocked, -std::numeric_limits<float>::infinity());
  return torch::log_softmax(u, 1);
}

}  // namespace nctd::learn
