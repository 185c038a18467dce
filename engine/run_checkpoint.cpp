#include "engine/run_checkpoint.hpp"

#include <filesystem>
#include <stdexcept>

#include "io/binary_archive.hpp"

namespace stribeck {

void write_checkpoint(const Scene& scene, Simulation& sim, const ObservableRecorder& rec, const Schedule& s) {
  ArchiveWriter out(scene.output.directory + "/" + kCheckpointFile);
  out.put(scene.resolved_toml);
  sim.save(out);
  rec.save(out);
  out.put(s.next_sample);
  out.put(s.next_snapshot);
  out.put(s.next_checkpoint);
  out.put(s.snapshots);
  out.commit();
  sim.start_solver_afresh();
}

// True when a checkpoint of this very scene was found and restored.
bool restore_checkpoint(const Scene& scene, Simulation& sim, ObservableRecorder& rec, Schedule& s) {
  const std::string path = scene.output.directory + "/" + kCheckpointFile;
  if (!std::filesystem::exists(path)) return false;
  ArchiveReader in(path);
  if (in.get_string() != scene.resolved_toml)
    throw std::runtime_error("output.directory = '" + scene.output.directory +
                             "' holds a checkpoint of a different scene; remove it or choose another directory");
  sim.restore(in);
  rec.restore(in);
  s.next_sample = in.get_double();
  s.next_snapshot = in.get_double();
  s.next_checkpoint = in.get_double();
  s.snapshots = in.get_int();
  return true;
}

void branch_from_checkpoint(const Scene& scene, Simulation& sim) {
  ArchiveReader in(scene.particles.checkpoint);
  in.get_string();  // the parent's scene: its settings give way to this one's
  try {
    sim.restore(in);
  } catch (const std::exception& e) {
    throw std::runtime_error("particles.checkpoint = '" + scene.particles.checkpoint + "': " + e.what());
  }
  sim.restart_clock();
  sim.set_shear_rate(scene.flow.shear_rate);
}

}  // namespace stribeck
