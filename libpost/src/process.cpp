// One pass over a run's snapshots (process.h).
#include "sekiryu/post/process.h"

#include "sekiryu/post/run_files.h"
#include "sekiryu/sim/snapshot_io.h"

namespace sekiryu::post {

void process_snapshots(const std::vector<std::string>& snapshots, const std::vector<Stage*>& stages) {
  for (size_t k = 0; k < snapshots.size(); ++k) {
    SnapshotMeta m;
    const ParticleSet p = read_run_snapshot(snapshots[k], &m);  // InputError naming the file
    for (Stage* s : stages) s->add(k, snapshots[k], m, p);
  }
}

size_t process_run(const std::string& run_dir, const std::vector<Stage*>& stages) {
  const std::vector<std::string> snaps = list_snapshots(run_dir);
  process_snapshots(snaps, stages);
  return snaps.size();
}

}  // namespace sekiryu::post
