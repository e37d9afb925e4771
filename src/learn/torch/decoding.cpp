#include "learn/torch/decoding.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "learn/rl_support.h"

namespace nctd::learn {

DayBatch make_batch(const std::vector<const Instance*>& days) {
  DayBatch b;
  for (const Instance* day : days) {
    if (!b.days.empty() && day->num_users() != b.users())
      throw InputError(day->name(), "a batch holds days of one size: " + std::to_string(day->num_users()) +
                                        " users, the batch " + std::to_string(b.users()));
    b.days.push_back(day);
    b.features.push_back(node_features(*day));
  }
  return b;
}

torch::Tensor node_inputs(const DayBatch& batch, const PolicyConfig& config) {
  const int64_t days = static_cast<int64_t>(batch.days.size()), nodes = batch.users() + 1;
  const int width = config.input_width();
  torch::Tensor t = torch::zeros({days, nodes, width});
  auto a = t.accessor<float, 3>();
  for (int64_t b = 0; b < days; ++b) {
    const Features& f = batch.features[b];
    for (int64_t i = 0; i < nodes; ++i) {
      for (int k = 0; k < Features::kPerNode; ++k) a[b][i][k] = f.at(static_cast<int>(i), k);
      if (config.inc_all) {  // deg_i / (1 + deg_i): how constrained i is; the pairs themselves bias attention
        float degree = 0;
        for (int64_t j = 1; j < nodes; ++j) degree += f.incompatible[static_cast<size_t>(i * nodes + j)];
        a[b][i][Features::kPerNode] = degree / (1 + degree);
        continue;
      }
      // inc_i over users 1..min(N, inc_width); column 0 (the facility) is never set.
      for (int64_t j = 1; j < nodes && j <= config.inc_width; ++j)
        a[b][i][Features::kPerNode + j - 1] = f.incompatible[static_cast<size_t>(i * nodes + j)];
    }
  }
  return t;
}

torch::Tensor incompatible_pairs(const DayBatch& batch) {
  const int64_t days = static_cast<int64_t>(batch.days.size()), nodes = batch.users() + 1;
  torch::Tensor t = torch::zeros({days, nodes, nodes});
  auto a = t.accessor<float, 3>();
  for (int64_t b = 0; b < days; ++b)
    for (int64_t i = 0; i < nodes; ++i)
      for (int64_t j = 0; j < nodes; ++j)
        a[b][i][j] = batch.features[b].incompatible[static_cast<size_t>(i * nodes + j)];
  return t;
}

Encoded encode_batch(Policy& policy, const DayBatch& batch, const StopCheck& stop) {
  const torch::Device device = device_of(policy);
  const PolicyConfig& config = policy->config();
  const torch::Tensor pairs = config.inc_all ? incompatible_pairs(batch).to(device) : torch::Tensor();
  return policy->encode(node_inputs(batch, config).to(device), stop, pairs);
}

namespace {

// The decoder's per-step inputs for every day; a finished day gets a dummy
// row (the facility allowed) whose output the caller ignores.
struct StepInputs {
  torch::Tensor last, state, inc_board, allowed;
};

StepInputs step_inputs(const DayBatch& batch, const std::vector<DecodeState>& states, const PolicyConfig& config) {
  const int64_t days = static_cast<int64_t>(states.size()), nodes = batch.users() + 1;
  const int64_t board_width = config.board_width(nodes);
  // With inc_all the board covers every node (column j = node j); the rows form reads users 1..inc_width.
  const int64_t first_column = config.inc_all ? 0 : 1;
  StepInputs in;
  in.last = torch::zeros({days}, torch::kInt64);
  in.state = torch::zeros({days, config.state_width});
  in.inc_board = torch::zeros({days, board_width});
  in.allowed = torch::zeros({days, nodes}, torch::kBool);
  auto last = in.last.accessor<int64_t, 1>();
  auto state = in.state.accessor<float, 2>();
  auto inc = in.inc_board.accessor<float, 2>();
  auto allowed = in.allowed.accessor<bool, 2>();
  for (int64_t b = 0; b < days; ++b) {
    const DecodeState& s = states[b];
    last[b] = s.last();
    const DecodeContext c = decode_context(batch.features[b], s);
    for (int k = 0; k < config.state_width; ++k) state[b][k] = c.values[k];
    for (int64_t j = 1; j < nodes && j - first_column < board_width; ++j)
      inc[b][j - first_column] = s.incompatible_on_board()[j] ? 1.0f : 0.0f;
    if (s.finished()) {
      allowed[b][0] = true;
      continue;
    }
    for (int64_t v = 0; v < nodes; ++v) allowed[b][v] = s.allowed()[v] != 0;
  }
  return in;
}

StepInputs on_device(StepInputs in, torch::Device device) {
  if (device.is_cpu()) return in;
  return {in.last.to(device), in.state.to(device), in.inc_board.to(device), in.allowed.to(device)};
}

std::vector<DecodeState> start_states(const DayBatch& batch) {
  std::vector<DecodeState> states;
  for (const Instance* day : batch.days) states.emplace_back(*day);
  return states;
}

bool all_finished(const std::vector<DecodeState>& states) {
  return std::all_of(states.begin(), states.end(), [](const DecodeState& s) { return s.finished(); });
}

}  // namespace

torch::Device device_of(Policy& policy) {
  const auto params = policy->parameters();
  return params.empty() ? torch::Device(torch::kCPU) : params.front().device();
}

namespace {

// Steps every day's state along its sequence (DecodeState::follow, so a
// sequence the masks refuse is refused naming the day and position); before
// each step, on_step(inputs, rows, targets): the step's inputs for every day,
// the days still decoding and the node each of them takes.
template <class OnStep>
void replay(const DayBatch& batch, const std::vector<std::vector<int>>& sequences, const PolicyConfig& config,
            torch::Device device, OnStep on_step) {
  TORCH_CHECK(sequences.size() == batch.days.size(), "one sequence per day");
  auto refused = [&](size_t b, const InputError& e) {
    return InputError(batch.days[b]->name(), std::string("label: ") + e.what());
  };
  std::vector<DecodeState> states = start_states(batch);
  size_t longest = 0;
  for (const auto& s : sequences) longest = std::max(longest, s.size());
  for (size_t t = 0; t < longest; ++t) {
    const StepInputs in = on_device(step_inputs(batch, states, config), device);
    std::vector<int64_t> rows, targets;
    for (size_t b = 0; b < states.size(); ++b) {
      if (t >= sequences[b].size()) continue;
      rows.push_back(static_cast<int64_t>(b));
      targets.push_back(sequences[b][t]);
      try {
        states[b].follow(sequences[b][t], t);
      } catch (const InputError& e) {
        throw refused(b, e);
      }
    }
    on_step(in, torch::tensor(rows).to(device), torch::tensor(targets).to(device));
  }
  for (size_t b = 0; b < states.size(); ++b)
    if (!states[b].finished())
      throw refused(b, InputError("sequence", "ends before decoding does (the last route is not closed)"));
}

}  // namespace

torch::Tensor teacher_forcing_loss(Policy& policy, const DayBatch& batch,
                                   const std::vector<std::vector<int>>& sequences, int64_t* steps_out) {
  const torch::Device device = device_of(policy);
  const Encoded enc = encode_batch(policy, batch);
  torch::Tensor total = torch::zeros({}, torch::TensorOptions().device(device));
  int64_t steps = 0;
  replay(batch, sequences, policy->config(), device,
         [&](const StepInputs& in, const torch::Tensor& rows, const torch::Tensor& targets) {
           const torch::Tensor logp = policy->log_probs(enc, in.last, in.state, in.inc_board, in.allowed);
           total = total - logp.index({rows, targets}).sum();
           steps += rows.size(0);
         });
  if (steps_out) *steps_out = steps;
  return total / static_cast<double>(std::max<int64_t>(steps, 1));
}

torch::Tensor distillation_kl(Policy& student, Policy& teacher, const DayBatch& batch,
                              const std::vector<std::vector<int>>& sequences) {
  const PolicyConfig& sc = student->config();
  const PolicyConfig& tc = teacher->config();
  if (tc.inc_width != sc.inc_width || tc.inc_all != sc.inc_all || tc.state_width != sc.state_width)
    throw InputError("teacher",
                     "the teacher reads other inputs than the student (incompatibility " +
                         (tc.inc_all ? std::string("of every user") : std::to_string(tc.inc_width) + " columns") +
                         " and " + std::to_string(tc.state_width) + " state features, the student " +
                         (sc.inc_all ? std::string("of every user") : std::to_string(sc.inc_width) + " columns") +
                         " and " + std::to_string(sc.state_width) + ")");
  const torch::Device device = device_of(student);
  const Encoded enc_s = encode_batch(student, batch);
  Encoded enc_t;
  {
    torch::NoGradGuard no_grad;  // the teacher is fixed
    enc_t = encode_batch(teacher, batch);
  }
  torch::Tensor total = torch::zeros({}, torch::TensorOptions().device(device));
  int64_t steps = 0;
  replay(batch, sequences, sc, device, [&](const StepInputs& in, const torch::Tensor& rows, const torch::Tensor&) {
    const torch::Tensor lp_s = student->log_probs(enc_s, in.last, in.state, in.inc_board, in.allowed);
    torch::Tensor lp_t;
    {
      torch::NoGradGuard no_grad;
      lp_t = teacher->log_probs(enc_t, in.last, in.state, in.inc_board, in.allowed);
    }
    // KL(teacher || student) over the allowed nodes (masked ones have p = 0 and log p = -inf).
    const torch::Tensor allowed = in.allowed.index({rows});
    const torch::Tensor t = lp_t.index({rows}), s = lp_s.index({rows});
    const torch::Tensor terms = (t.exp() * (t - s)).masked_fill(allowed.logical_not(), 0.0);
    total = total + terms.sum();
    steps += rows.size(0);
  });
  return total / static_cast<double>(std::max<int64_t>(steps, 1));
}

Rollout rollout(Policy& policy, const DayBatch& batch, bool greedy, torch::Generator* generator,
                const std::vector<int>* first, const StopCheck& stop) {
  TORCH_CHECK(!first || first->size() == batch.days.size(), "one first node per day");
  if (stop && stop()) return {};
  const torch::Device device = device_of(policy);
  const Encoded enc = encode_batch(policy, batch, stop);
  if (!enc.nodes.defined()) return {};  // stopped between two encoder layers
  std::vector<DecodeState> states = start_states(batch);
  const int64_t days = static_cast<int64_t>(states.size());
  torch::Tensor total = torch::zeros({days}, torch::TensorOptions().device(device));
  for (int64_t t = 0; !all_finished(states); ++t) {
    if (stop && stop()) return {};
    const StepInputs in = on_device(step_inputs(batch, states, policy->config()), device);
    const torch::Tensor logp = policy->log_probs(enc, in.last, in.state, in.inc_board, in.allowed);
    torch::Tensor choice;
    if (t == 0 && first) {
      choice = torch::tensor(std::vector<int64_t>(first->begin(), first->end()), torch::kInt64);
    } else if (greedy) {
      choice = logp.argmax(1).to(torch::kCPU);
    } else {
      c10::optional<torch::Generator> gen;
      if (generator) gen = *generator;
      choice = torch::multinomial(logp.detach().exp().to(torch::kCPU), 1, false, gen).squeeze(1);
    }
    auto c = choice.accessor<int64_t, 1>();
    std::vector<float> live(static_cast<size_t>(days), 0.0f);
    for (int64_t b = 0; b < days; ++b) {
      if (states[b].finished()) continue;
      live[b] = 1;
      states[b].step(static_cast<int>(c[b]));  // InternalError when a forced first node is not allowed
    }
    // Finished days' dummy rows contribute nothing.
    const torch::Tensor picked = logp.gather(1, choice.to(device).unsqueeze(1)).squeeze(1);
    total = total + picked * torch::tensor(live).to(device);
  }
  Rollout r;
  for (const DecodeState& s : states) {
    r.plans.push_back(s.plan());
    r.sequences.push_back(s.sequence());
  }
  r.log_prob = total;
  return r;
}

StopCheck any_stop(StopToken& stop) {
  return [&stop] { return stop.stop_requested(); };
}

StopCheck interrupt_only(StopToken& stop) {
  return [&stop] {
    const std::atomic<bool>* flag = stop.interrupt();
    if (stop.reason() != StopReason::Interrupted && !(flag && flag->load())) return false;
    stop.stop_requested();  // records the interrupt (unless a time limit tripped first)
    return true;
  };
}

std::vector<Solution> decode(Policy& policy, const DayBatch& batch, bool greedy, torch::Generator* generator,
                             const StopCheck& stop) {
  torch::NoGradGuard no_grad;
  return rollout(policy, batch, greedy, generator, nullptr, stop).plans;
}

DayBatch augmented_batch(const DayBatch& batch, int k) {
  DayBatch out = batch;
  for (Features& f : out.features) f = augmented(f, k);
  return out;
}

}  // namespace nctd::learn
