#pragma once
// Supervised training of the policy (paper Algorithm 2, SPEC §4): teacher
// forcing along the labels, cross-entropy averaged over B x T, Adam; after
// every epoch a validation pass (teacher-forcing loss, and greedy decoding +
// Algorithm 3 on held-out days: Viol.% and OT against the labels') and
// checkpoints. The request and the run directory's files: learn/train_request.h;
// the loop (run directory, resuming, stop token): learn/torch/training_loop.h.
//
// Determinism: the weights start from torch::manual_seed(seed); epoch e's
// batch order comes from the project's Rng seeded from (seed, e); batches
// hold days of one N. Nothing else is random (no dropout), so a resumed run
// continues exactly the curve an uninterrupted one draws (same thread count).
#include "learn/train_request.h"

namespace nctd::learn {

// InputError, before any step, for a bad request (no labels, a label set
// that cannot be read, a directory holding a run with other settings).
TrainSummary train(const TrainRequest& request);

}  // namespace nctd::learn
