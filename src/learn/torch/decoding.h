#pragma once
// Batches of days through the policy: the input tensors, teacher forcing
// along label sequences (paper Algorithm 2's loss), greedy and sampled
// decoding (Algorithm 1's inner step). Every step goes through a
// DecodeState per day, whose masks the policy obeys, so every decoded route
// keeps the route rules; the vehicle number is Algorithm 3's business
// (search::repair_vehicle_number).
#include <torch/torch.h>

#include <functional>
#include <vector>

#include "core/instance.h"
#include "core/solution.h"
#include "core/stop.h"
#include "learn/decode_state.h"
#include "learn/features.h"
#include "learn/torch/policy.h"

namespace nctd::learn {

// One batch: days of the same N, their features.
struct DayBatch {
  std::vector<const Instance*> days;
  std::vector<Features> features;
  int users() const { return days.empty() ? 0 : days.front()->num_users(); }
};
DayBatch make_batch(const std::vector<const Instance*>& days);  // throws InputError when the N differ

// B x (N+1) x config.input_width(): the features with inc rows padded or
// cut to inc_width, or with inc_all each node's incompatibility degree.
torch::Tensor node_inputs(const DayBatch& batch, const PolicyConfig& config);
// B x (N+1) x (N+1): 1 where two users may not ride together (inc_all's attention bias).
torch::Tensor incompatible_pairs(const DayBatch& batch);

// Where the policy's weights are; every input goes there.
torch::Device device_of(Policy& policy);

// The encoder's pass over a batch, with the inputs the policy's config asks
// for (node_inputs, and incompatible_pairs with inc_all), on its device.
// stop as for rollout (below): undefined tensors when it says stop.
Encoded encode_batch(Policy& policy, const DayBatch& batch, const std::function<bool()>& stop = {});

// Mean over every step of every day of -log p(label node), p by the policy
// with the states stepped along the labels (teacher forcing). Each sequence
// must decode (learn::decode_sequence); throws InputError naming the day and
// position otherwise.
// steps_out (optional): the number of decoding steps the mean is over.
torch::Tensor teacher_forcing_loss(Policy& policy, const DayBatch& batch,
                                   const std::vector<std::vector<int>>& sequences, int64_t* steps_out = nullptr);

// AMDKD's distillation term (Bi et al. 2022; temperature 1): the mean over
// every step of every day of KL(teacher || student) of the next-node
// distributions, both policies evaluated on the states along the sequences
// (the student's rollouts); the teacher gets no gradient. 0 when the two
// policies are the same. The policies must read the same incompatibility width.
torch::Tensor distillation_kl(Policy& student, Policy& teacher, const DayBatch& batch,
                              const std::vector<std::vector<int>>& sequences);

// Polled before the encoder and before every decoding step; true abandons
// the decoding, which then returns no plans (issue 31, item 13: one greedy
// decoding of a 5000-user day took 43 s, deaf to SIGTERM). Empty: never.
using StopCheck = std::function<bool()>;
// Every stop of the token: its time limit, an interrupt, a request.
StopCheck any_stop(StopToken& stop);
// Only an interrupt (SIGINT/SIGTERM, a service client's hang-up: the token's
// flag) or a programmatic request, not the time limit: for a method's first
// decoding, which completes under any time limit so that the method answers.
StopCheck interrupt_only(StopToken& stop);

// Decodes every day: greedy (the most probable allowed node) or sampling
// with the generator. The plans are what the decoding produced (routes
// beyond the fleet have no vehicle), not yet repaired; none when `stop`
// stopped it.
std::vector<Solution> decode(Policy& policy, const DayBatch& batch, bool greedy, torch::Generator* generator = nullptr,
                             const StopCheck& stop = {});

// The same decoding, keeping what REINFORCE needs: log_prob[b] = the sum of
// log p of day b's choices (a B tensor on the policy's device, with its
// graph unless under NoGradGuard). first: when given, day b's first choice is
// (*first)[b], a user (POMO's starts; its own log p counts too).
struct Rollout {
  std::vector<Solution> plans;
  std::vector<std::vector<int>> sequences;  // the nodes chosen (DecodeState::sequence)
  torch::Tensor log_prob;
};
// stop: as decode's (no plans, and no log_prob, when it stopped the rollout).
Rollout rollout(Policy& policy, const DayBatch& batch, bool greedy, torch::Generator* generator = nullptr,
                const std::vector<int>* first = nullptr, const StopCheck& stop = {});

// The batch with augmentation k (learn/rl_support.h) applied to every day's features.
DayBatch augmented_batch(const DayBatch& batch, int k);

}  // namespace nctd::learn
