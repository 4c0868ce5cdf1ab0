#pragma once
// Products as stages over one pass through a run's snapshots: each snapshot is read once and
// handed to every stage in order (export rasters and volumes, gauges, wall maps, level sets).
// Host-only.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "sekiryu/sim/particles.h"

namespace sekiryu::post {

class Stage {
 public:
  virtual ~Stage() = default;
  // Snapshot k of the pass (k = 0 first), with the path it was read from.
  virtual void add(size_t k, const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& p) = 0;
};

// A stage from a function, for a caller's own accumulation.
class FunctionStage : public Stage {
 public:
  using Fn = std::function<void(size_t, const std::string&, const SnapshotMeta&, const ParticleSet&)>;
  explicit FunctionStage(Fn f) : f_(std::move(f)) {}
  void add(size_t k, const std::string& snapshot, const SnapshotMeta& m, const ParticleSet& p) override {
    f_(k, snapshot, m, p);
  }

 private:
  Fn f_;
};

// Reads every snapshot of `snapshots` in order (read_run_snapshot) and hands it to each stage.
void process_snapshots(const std::vector<std::string>& snapshots, const std::vector<Stage*>& stages);

// process_snapshots over list_snapshots(run_dir); returns the number of snapshots.
size_t process_run(const std::string& run_dir, const std::vector<Stage*>& stages);

}  // namespace sekiryu::post
