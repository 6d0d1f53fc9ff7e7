#include "sensornet/app/shutdown.hpp"

#include <pthread.h>
#include <signal.h>

namespace sensornet::app {
namespace {

sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // private: wakes the signal thread on destruction
  return set;
}

}  // namespace

Shutdown::Shutdown() {
  const sigset_t set = shutdown_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this, set] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (sig == SIGUSR2) return;
      notify(sig);
    }
  });
}

Shutdown::~Shutdown() {
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

void Shutdown::on_request(std::function<void()> callback) {
  callbacks_.push_back(std::move(callback));
}

void Shutdown::request() { notify(0); }

int Shutdown::exit_code() const {
  const int sig = signal_.load();
  return sig > 0 ? 128 + sig : 1;
}

const char* Shutdown::signal_name() const {
  switch (signal_.load()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a request";
  }
}

void Shutdown::notify(int sig) {
  if (requested_.exchange(true)) return;
  signal_ = sig;
  for (const auto& cb : callbacks_) cb();
}

}  // namespace sensornet::app
