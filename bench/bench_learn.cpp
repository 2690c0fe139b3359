// Scenario benchmark of the MANN (prints its figures; not a timed test).
// Run: build/bench/bench_learn [samples=9600] [threads=2]
// Training throughput of the authors' network (124 inputs, 91 outputs, K = 4, 32 / 512 hidden, dropout 0.3)
// on a synthetic dataset of that shape, for batch sizes 32 (the authors'), 128 (mann512.mann's) and 256, with
// `threads` torch threads; then the Eigen inference of one sample (generation::Mann::predict) with the trained
// weights, with 1 and 2 inference threads (generation.inference_threads). The load average is printed: the
// figures depend on it (the development VM is shared).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "../tests/learn/SyntheticDataset.hpp"
#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/learn/Training.hpp"

namespace sw = stylewalk;

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::atoi(argv[1]) : 9600;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2;
  if (samples < 256 || threads < 1) return std::fprintf(stderr, "usage: bench_learn [samples>=256] [threads>=1]\n"), 2;
  {
    std::ifstream f("/proc/loadavg");
    std::string load;
    std::getline(f, load);
    std::printf("load average %s\n", load.c_str());
  }
  auto d = sw::testing::syntheticDataset(samples, 124, 91);
  for (auto& c : d.clips) c.validation = false;  // time the training steps only
  sw::learn::TrainResult trained;
  for (int batch : {32, 128, 256}) {
    sw::learn::TrainParams p;
    p.batch_size = batch;
    p.threads = threads;
    p.epochs = 2;  // the first one warms up (allocations, OpenMP pool)
    trained = sw::learn::train(d, p);
    const auto& e = trained.history.back();
    std::printf("training, batch %3d, %d threads: %.0f samples/s (%.1f ms per step), %.1f s per epoch of 150k samples\n",
                batch, p.threads, e.samples_per_s, 1e3 * batch / e.samples_per_s, 150000.0 / e.samples_per_s);
  }

  for (const int threads : {1, 2}) {
    sw::generation::Mann mann(trained.weights, threads);
    std::vector<double> us;
    const int calls = 20000;
    us.reserve(calls);
    float sink = 0;
    for (int i = 0; i < calls; ++i) {
      const Eigen::VectorXf x = d.X.row(i % d.samples()).transpose();
      const auto t0 = std::chrono::steady_clock::now();
      sink += mann.predict(x)[0];
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(us.begin(), us.end());
    std::printf("Eigen inference, one sample (124 -> 91), %d thread(s): median %.1f us, p99 %.1f us, max %.1f us"
                "  (%g)\n",
                threads, us[us.size() / 2], us[us.size() * 99 / 100], us.back(), static_cast<double>(sink) * 0.0);
  }
  return 0;
}
