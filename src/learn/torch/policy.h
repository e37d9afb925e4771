#pragma once
// The paper's encoder-decoder policy (sec. 4.1.1, after Kool et al.'s
// attention model) in LibTorch. Only src/learn/torch/ includes torch.
//
// Encoder: in_i = [x, y, wheel, TS, TG, task; inc_i] (learn/features.h; inc_i
// padded or cut to the model's inc_width, the N it was built for) -> linear
// embedding d_h -> L x [h + MHA(h), normalised; h + FF(h), normalised] ->
// node embeddings H and their mean.
// With inc_all (issue 33: every user's pairs, at any N) in_i = [x, y, wheel,
// TS, TG, task, deg_i / (1 + deg_i)] (deg_i: users i may not ride with), each
// layer's attention logits get a learned per-head bias b_h on every
// incompatible pair (i, j), and inc^board in the decoder's context is the
// mean embedding of the users now blocked by someone on board (d_h wide;
// zeros when none is). The paper's fixed-width rows read only the first
// inc_width users' pairs. Normalisation: LayerNorm over d_h (the
// paper says "normalisation"; Kool et al. use batch norm, whose statistics
// would tie a greedy decode of one day to its batch).
// Decoder, per step: h_c = [mean; h_last; user^W, user^N, curtime, vc^1,
// vc^2; inc^board] -> FF -> glimpse (multi-head attention of that query over
// H, masked) -> u = C tanh(q K^T / sqrt(d_h)), C = 10, masked to -inf where
// the node is not allowed -> log-softmax. The keys and values of H are
// computed once per day (encode()) and reused at every step.
#include <torch/torch.h>

#include <functional>
#include <string>

namespace nctd::learn {

struct PolicyConfig {
  int d_h = 128;         // embedding width: 64, 128 or 256 in the paper
  int layers = 3;        // L
  int heads = 8;         // eta
  int ff_hidden = 512;   // the feed-forward layers' hidden width (Kool et al.)
  int inc_width = 20;    // users whose incompatibility rows the model reads (its N); unused with inc_all
  bool inc_all = false;  // every user's pairs: attention bias + blocked-users embedding (above)
  int state_width = 5;   // decoder state features read: 5 (the paper's) or 9 (fleet-aware, features.h)
  double clip = 10;      // C
  int input_width() const { return inc_all ? 7 : 6 + inc_width; }
  int context_width() const { return 2 * d_h + state_width + (inc_all ? d_h : inc_width); }
  // The width of the decoder's inc^board input: inc_width, or N + 1 (every node) with inc_all.
  int64_t board_width(int64_t nodes) const { return inc_all ? nodes : inc_width; }
};

// The encoder's output for a batch of days of one size, with the decoder's
// per-day projections cached.
struct Encoded {
  torch::Tensor nodes;      // B x (N+1) x d_h
  torch::Tensor graph;      // B x d_h (mean of nodes)
  torch::Tensor glimpse_k;  // B x heads x (N+1) x d_k
  torch::Tensor glimpse_v;  // B x heads x (N+1) x d_k
  torch::Tensor logit_k;    // B x (N+1) x d_h
};

class EncoderLayerImpl : public torch::nn::Module {
 public:
  // pair_bias: a learned per-head bias on the attention logits of incompatible pairs (inc_all).
  EncoderLayerImpl(int d_h, int heads, int ff_hidden, bool pair_bias = false);
  // B x n x d_h. Attention is computed for a block of query rows at a time once the whole B x heads x n x n
  // matrix would pass `block_entries` (one block, exactly as before, below that): memory is bounded by a block
  // and `stop` (optional) is polled between blocks (issue 31, 13b: one layer took 10 s at N = 5000, unpolled);
  // when it says stop, the result is undefined.
  static constexpr int64_t kAttentionBlockEntries = int64_t{1} << 24;  // 64 MB of floats
  // incompatible: B x n x n (0/1 floats), required with pair_bias, ignored without.
  torch::Tensor forward(const torch::Tensor& h, const std::function<bool()>& stop = {},
                        int64_t block_entries = kAttentionBlockEntries, const torch::Tensor& incompatible = {});

 private:
  int heads_;
  torch::Tensor pair_bias_;  // heads; undefined without pair_bias
  torch::nn::Linear q_{nullptr}, k_{nullptr}, v_{nullptr}, out_{nullptr};
  torch::nn::Linear ff1_{nullptr}, ff2_{nullptr};
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr};
};
TORCH_MODULE(EncoderLayer);

class PolicyImpl : public torch::nn::Module {
 public:
  explicit PolicyImpl(const PolicyConfig& config);
  const PolicyConfig& config() const { return config_; }

  // inputs: B x (N+1) x input_width; incompatible: B x (N+1) x (N+1), 0/1
  // floats, required with inc_all (learn/torch/decoding.h builds both).
  // stop (optional) is polled before each layer (issue 31, item 13: one pass takes about 30 s at N = 5000); when
  // it says stop, the result's tensors are undefined.
  Encoded encode(const torch::Tensor& inputs, const std::function<bool()>& stop = {},
                 const torch::Tensor& incompatible = {});
  // Log-probabilities B x (N+1) of the next node. last: B (int64, node index);
  // state: B x state_width (DecodeContext); inc_board: B x board_width(N+1); allowed: B x
  // (N+1) bool (DecodeState::allowed). A row with nothing allowed is an error
  // of the caller.
  torch::Tensor log_probs(const Encoded& e, const torch::Tensor& last, const torch::Tensor& state,
                          const torch::Tensor& inc_board, const torch::Tensor& allowed);

 private:
  PolicyConfig config_;
  torch::nn::Linear embed_{nullptr};
  torch::nn::ModuleList layers_{nullptr};
  torch::nn::Linear context1_{nullptr}, context2_{nullptr};  // FF(h_c)
  torch::nn::Linear glimpse_q_{nullptr}, glimpse_k_{nullptr}, glimpse_v_{nullptr}, glimpse_out_{nullptr};
  torch::nn::Linear logit_k_{nullptr};
};
TORCH_MODULE(Policy);

}  // namespace nctd::learn
