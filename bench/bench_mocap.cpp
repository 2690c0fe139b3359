// Retargeting throughput over the whole mocap folder: every clip read, trimmed,
// retargeted, resampled to 50 Hz and assessed, in parallel; the figure is source (mocap) frames per second.
//   bench_mocap [MOCAP_DIR (default ../shared/mocap)] [THREADS (default 2)]
#include <chrono>
#include <cstdlib>
#include <iostream>

#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/robot/MujocoModel.hpp"

namespace sw = stylewalk;

int main(int argc, char** argv) {
  const std::filesystem::path dir = argc > 1 ? argv[1] : STYLEWALK_ROOT "/../shared/mocap";
  sw::mocap::DatasetParams dp;
  dp.threads = argc > 2 ? std::atoi(argv[2]) : 2;
  try {
    const auto clips = sw::mocap::findClips(dir, sw::mocap::defaultMappingDir(), "", "");
    const auto t0 = std::chrono::steady_clock::now();
    const auto b = sw::mocap::buildDataset(clips, sw::robot::loadModel(sw::robot::defaultModelPath()), {}, dp,
                                           "bench_mocap", nullptr);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& s = b.summary;
    std::cout << "clips " << clips.size() << ", source frames " << s["source_frames"] << ", threads " << dp.threads
              << "\nretargeting (read, IK, contacts, resample, assess): " << s["retarget_wall_time_s"].get<double>()
              << " s = " << s["retarget_frames_per_s"].get<double>() << " source frames/s (goal >= 2000); "
              << s["motion_frames"] << " robot frames at 50 Hz"
              << "\nwhole dataset in memory (+ mirror, features, statistics): " << total << " s, " << s["samples"]
              << " samples\n";
  } catch (const sw::io::InputError& e) {
    std::cerr << "bench_mocap: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
