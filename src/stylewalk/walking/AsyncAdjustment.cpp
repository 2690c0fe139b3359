#include "stylewalk/walking/AsyncAdjustment.hpp"

#include <dlfcn.h>

#include <algorithm>

namespace stylewalk::walking {

namespace {
// Room for the plans the buffers will hold: the nominal's current size with headroom (the MANN's plan grows by a
// few steps per regeneration; its centroidal reference keeps its length).
template <class T>
void reserveFor(std::vector<T>& v, const std::vector<T>& like) {
  v.reserve(std::max<size_t>({2 * like.size(), like.capacity(), 256}));
}
}  // namespace

AsyncAdjustment::AsyncAdjustment(adjustment::CentroidalMpc& mpc, const control::Plan& nominal)
    : mpc_(mpc),
      worker_([this] {
                mpc_.setMaxIterations(max_iterations_);
                solution_ = &mpc_.solve(t_, state_, nominal_, adjusted_);
              },
              [] {
                // OpenMP's thread count is per thread: the one CentroidalMpc pinned to 1 is the constructing
                // thread's, so pin this one too (MUMPS must not share threads with OpenMP, see CentroidalMpc.cpp)
                if (auto omp = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "omp_set_num_threads"))) omp(1);
              }) {
  for (int f = 0; f < 2; ++f) {
    reserveFor(nominal_.feet[f].steps, nominal.feet[f].steps);
    reserveFor(adjusted_[f].steps, nominal.feet[f].steps);
  }
  reserveFor(nominal_.centroidal.samples, nominal.centroidal.samples);
}

void AsyncAdjustment::request(double t, const adjustment::MpcState& state, int max_iterations,
                              const control::Plan& nominal, const control::ContactSequence adjusted[2]) {
  // the worker is idle (busy_ false): these buffers are ours
  t_ = t;
  state_ = state;
  max_iterations_ = max_iterations;
  for (int f = 0; f < 2; ++f) {
    nominal_.feet[f].steps = nominal.feet[f].steps;  // copy assignment keeps the capacity
    adjusted_[f].steps = adjusted[f].steps;
  }
  nominal_.centroidal.t0 = nominal.centroidal.t0;
  nominal_.centroidal.dt = nominal.centroidal.dt;
  nominal_.centroidal.samples = nominal.centroidal.samples;
  nominal_.posture = nominal.posture;  // the solve reads contacts and centroidal references only
  busy_ = true;
  worker_.submit();
}

const adjustment::MpcSolution* AsyncAdjustment::ready() {
  if (!busy_ || !worker_.idle()) return nullptr;
  busy_ = false;
  return solution_;
}

}  // namespace stylewalk::walking
