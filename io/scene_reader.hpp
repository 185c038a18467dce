// Reading a scene: TOML file + command-line overrides -> validated, fully defaulted Scene.
// The reader is strict on purpose: a misspelt key or a value out of range in a long run is far more
// expensive than an error at start-up, so anything it does not know is rejected, naming the file, the
// key, the offending value and what would have been accepted.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "core/scene.hpp"

namespace stribeck {

// Any problem with a scene (unreadable file, TOML syntax, unknown key, bad type or value).
// The command-line front end maps it to exit code 2.
struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Reads the TOML scene at `path`, applies `overrides` ("section.key=value", later ones win), validates
// everything and fills defaults. scene.source = path; scene.resolved_toml holds every key of every present
// section (defaults and derived values included), and reading it back gives the same Scene.
//
// Override values are parsed as TOML values (`box=[15,15,20]`, `time.dt=1e-4`, `stress.einstein=true`);
// text that is not valid TOML is taken as a string, so `solver.ordering=metis` needs no quotes. Naming a key
// of an interaction section ([lubrication], [repulsion], [nondlvo], [vdw], [contact]) enables it.
// Relative particles.configuration paths are resolved against the scene file's directory and stored absolute.
//
// The files the scene names are read as a run reads them (docs/input-guarantees.md): particles.configuration
// must be a readable regular file holding particles that fit the box without overlapping, and
// particles.checkpoint an intact checkpoint of this version. A configuration with particles outside the box
// is accepted, wrapped, with one warning on stderr.
Scene read_scene(const std::string& path, const std::vector<std::string>& overrides = {});
// Set by a process that re-executes itself after reading its scene (its threads, app/main.cpp): the new process
// reads the scene without repeating its warnings.
inline constexpr const char* kSceneWarnedVariable = "STRIBECK_SCENE_WARNED";

// Same, from TOML text, without reading the files it names; `source` names it in messages and locates
// relative configuration paths.
Scene parse_scene(const std::string& toml_text, const std::string& source,
                  const std::vector<std::string>& overrides = {});

}  // namespace stribeck
