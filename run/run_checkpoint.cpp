#include "run/run_checkpoint.hpp"

#include <filesystem>
#include <stdexcept>

#include "core/binary_archive.hpp"

namespace stribeck {

void write_checkpoint(const Scene& scene, Simulation& sim, const ObservableRecorder& rec, const Schedule& s) {
  ArchiveWriter out(checkpoint_path(scene));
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

// True when a checkpoint of this very scene was found and restored. The archive checks its version and
// checksum when opened, before any of it reaches the simulation: a damaged file is refused, never resumed.
bool restore_checkpoint(const Scene& scene, Simulation& sim, ObservableRecorder& rec, Schedule& s) {
  const std::string path = checkpoint_path(scene);
  std::error_code ec;
  const auto status = std::filesystem::symlink_status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) return false;
  const std::string advice = "; remove " + path + " to start this run afresh, or set output.directory elsewhere";
  try {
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
    in.expect_end();
  } catch (const ArchiveError& e) {
    throw std::runtime_error("output.directory = '" + scene.output.directory + "' cannot be resumed: " + e.what() +
                             advice);
  }
  return true;
}

void branch_from_checkpoint(const Scene& scene, Simulation& sim) {
  try {
    ArchiveReader in(scene.particles.checkpoint);
    in.get_string();  // the parent's scene: its settings give way to this one's
    sim.restore(in);
  } catch (const std::exception& e) {
    throw std::runtime_error("particles.checkpoint = '" + scene.particles.checkpoint + "': " + e.what());
  }
  sim.restart_clock();
  sim.set_shear_rate(scene.flow.shear_rate);
}

}  // namespace stribeck
