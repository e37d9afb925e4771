#include "apps/stop_signals.h"

#include <pthread.h>

#include <csignal>

namespace nctd::cli {

namespace {

std::atomic<bool> g_interrupted{false};

}  // namespace

const std::atomic<bool>* interrupt_flag() { return &g_interrupted; }

StopSignals::StopSignals() {
  g_interrupted.store(false);
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, &old_mask_);
  waiter_ = std::thread([this] { wait(); });
}

StopSignals::~StopSignals() {
  done_.store(true);
  waiter_.join();
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);  // a signal still pending now acts as usual
}

void StopSignals::wait() {
  const timespec tick{0, 50'000'000};  // 50 ms: how soon the destructor is noticed
  while (!done_.load()) {
    const int sig = sigtimedwait(&set_, nullptr, &tick);
    if (sig < 0) continue;
    if (!g_interrupted.exchange(true)) continue;  // first signal: stop cleanly
    // Second signal: terminate the way the signal would have.
    signal(sig, SIG_DFL);
    sigset_t one;
    sigemptyset(&one);
    sigaddset(&one, sig);
    pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
    raise(sig);
  }
}

}  // namespace nctd::cli
