#include "app/scan_points.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "app/scan_progress.hpp"
#include "io/directory_lock.hpp"
#include "io/json_file.hpp"
#include "io/scene_reader.hpp"
#include "run/run.hpp"
#include "run/run_checkpoint.hpp"

namespace stribeck {
namespace {

namespace fs = std::filesystem;
constexpr const char* kCheckpoint = kCheckpointFile;

// ------------------------------------------------------------------------------------------------
// Signals: the handler only records; the scheduling loop forwards them to the children, which run in process
// groups of their own so that a Ctrl-C on the terminal reaches each of them exactly once, through us.

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_signals = 0;

extern "C" void on_signal(int sig) {
  if (!g_signal) g_signal = sig;
  g_signals = g_signals + 1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The child's own last word, which for a failed start names the problem (bad scene, unwritable directory).
std::string last_line(const std::string& path) {
  std::istringstream in(read_text(path));
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.size() > 300) last = last.substr(0, 300) + "...";
  return last;
}

// The first line where two resolved scenes differ ("" if none), as section.key = value there and now.
std::string first_difference(const std::string& there, const std::string& now) {
  std::istringstream a(there), b(now);
  std::string la, lb, section;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga && !gb) return "";
    if (gb && lb.size() > 2 && lb.front() == '[') section = lb.substr(1, lb.find(']') - 1) + ".";
    if (ga && gb && la == lb) continue;
    const auto eq = gb ? lb.find(" = ") : std::string::npos;
    if (ga && eq != std::string::npos && la.compare(0, eq + 3, lb, 0, eq + 3) == 0)
      return section + lb.substr(0, eq) + " = " + la.substr(eq + 3) + " there, " + lb.substr(eq + 3) + " now";
    return "'" + (ga ? la : "") + "' there, '" + (gb ? lb : "") + "' now";
  }
}

// Why a completed point's recorded scene is not the one the scan asks for now, or "" when it is. The record
// is read back through today's scene reader, so keys added to the program since then (with their defaults)
// do not count as a difference.
std::string scene_mismatch(const fs::path& recorded, const Scene& wanted) {
  std::error_code ec;
  if (!fs::exists(recorded, ec)) return "";  // nothing to compare; the summary's word is taken
  try {
    return first_difference(read_scene(recorded.string()).resolved_toml, wanted.resolved_toml);
  } catch (const SceneError& e) {
    return std::string("its scene.toml is not a valid scene for this version (") + e.what() + ")";
  }
}


void record_outcome(const Point& point) {
  std::error_code ec;
  if (!fs::is_directory(point.spec->directory, ec)) return;  // a point whose directory could not be made
  try {
    write_json_file((fs::path(point.spec->directory) / kPointOutcomeFile).string(),
                    {{"status", point.status}, {"message", point.message}});
  } catch (const std::exception& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
  }
}

PointState state_of_status(const std::string& status) {
  if (status == "completed") return PointState::completed;
  if (status == "interrupted") return PointState::interrupted;
  if (status == "not run") return PointState::pending;
  return PointState::failed;
}

// ------------------------------------------------------------------------------------------------
// Children.

// Starts the point; on failure before the child exists, records why and returns false.
bool launch(const ScanFile& scan, Point& point) {
  const ScanPoint& p = *point.spec;
  std::error_code ec;
  fs::create_directories(p.directory, ec);
  if (ec) {
    point.state = PointState::failed;
    point.status = "failed";
    point.message = "cannot create " + p.directory + " (" + ec.message() + ")";
    return false;
  }
  // An interrupted point resumes from the checkpoint its run left, which `stribeck run` restores by itself. One
  // that diverged, or whose directory holds the state of another scene, starts from scratch. Either way a
  // summary left by the earlier attempt must not describe this one should it be interrupted too.
  const fs::path dir(p.directory);
  const auto previous = read_json((dir / "summary.json").string());
  const bool diverged = previous && previous->value("status", "") == "diverged";
  if (diverged || !scene_mismatch(dir / "scene.toml", *point.scene).empty()) fs::remove(dir / kCheckpoint, ec);
  for (const char* stale : {"summary.json", "results.xdmf", kPointOutcomeFile}) fs::remove(dir / stale, ec);
  const std::string log = (fs::path(p.directory) / "log.txt").string();
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (log_fd < 0 || null_fd < 0) {
    point.state = PointState::failed;
    point.status = "failed";
    point.message = "cannot write " + log + " (" + std::strerror(errno) + ")";
    if (log_fd >= 0) ::close(log_fd);
    if (null_fd >= 0) ::close(null_fd);
    return false;
  }

  // Everything the child needs is built before fork: between fork and exec only async-signal-safe calls.
  const std::vector<std::string> args = command_of(scan, p);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    // A scan killed outright (SIGKILL) must not leave its points running unseen.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);
    dup2(null_fd, STDIN_FILENO);
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    execv("/proc/self/exe", argv.data());
    const char msg[] = "stribeck scan: cannot execute /proc/self/exe\n";
    if (write(STDERR_FILENO, msg, sizeof msg - 1) < 0) _exit(127);
    _exit(127);
  }
  ::close(log_fd);
  ::close(null_fd);
  if (pid < 0) {
    point.state = PointState::failed;
    point.status = "failed";
    point.message = std::string("cannot start a process (") + std::strerror(errno) + ")";
    return false;
  }
  setpgid(pid, pid);  // also here, so that a signal forwarded at once finds the group
  point.pid = pid;
  point.state = PointState::running;
  point.status = "running";
  return true;
}

void finish(Point& point, int wait_status, bool interrupted) {
  const ScanPoint& p = *point.spec;
  point.pid = -1;
  const std::string log = (fs::path(p.directory) / "log.txt").string();
  const auto summary = read_json((fs::path(p.directory) / "summary.json").string());
  point.summary = summary ? *summary : nlohmann::json();
  const std::string said = summary ? summary->value("status", "") : "";
  const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  if (code == 0 && said == "completed") {
    point.state = PointState::completed;
    point.status = "completed";
    point.message.clear();
    return;
  }
  if ((interrupted || said == "interrupted") && said != "diverged") {
    point.state = PointState::interrupted;
    point.status = "interrupted";
    point.message = WIFSIGNALED(wait_status) ? "stopped by " + signal_name(WTERMSIG(wait_status))
                                             : "stopped with exit code " + std::to_string(code);
    return;
  }
  point.state = PointState::failed;
  if (said == "diverged") {
    point.status = "diverged";
    point.message = summary->value("message", "run stopped");
  } else if (WIFSIGNALED(wait_status)) {
    point.status = "failed";
    point.message = "killed by " + signal_name(WTERMSIG(wait_status));
  } else {
    point.status = "failed";
    const std::string last = last_line(log);
    point.message = "exit code " + std::to_string(code) + (last.empty() ? "" : ": " + last);
  }
}

}  // namespace

std::optional<nlohmann::json> read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

std::string signal_name(int sig) {
  const char* name = sigabbrev_np(sig);
  return name ? std::string("SIG") + name : "signal " + std::to_string(sig);
}

std::vector<std::string> command_of(const ScanFile& scan, const ScanPoint& p) {
  // No --no-progress: the child's stderr is its log.txt, where the run writes a periodic progress line.
  std::vector<std::string> argv{"stribeck", "run", scan.base};
  for (const std::string& o : p.overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  return argv;
}

std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:") ==
                        std::string::npos)
    return s;
  std::string out = "'";
  for (char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

void install_scan_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int scan_signal() { return g_signal; }

void lock_output(const std::string& output) {
  static std::unique_ptr<DirectoryLock> held;
  try {
    held = std::make_unique<DirectoryLock>(output, ".scan.lock", "output = '" + output + "'", "stribeck scan");
  } catch (const DirectoryLockError& e) {
    throw ScanError(e.what());
  }
}

std::vector<Point> classify(const ScanFile& scan, const std::vector<Scene>& scenes) {
  std::vector<Point> points;
  std::string mismatched;
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    Point& pt = points.emplace_back();
    pt.spec = &scan.points[i];
    pt.scene = &scenes[i];
    const fs::path dir(pt.spec->directory);
    const auto summary = read_json((dir / "summary.json").string());
    if (!summary || summary->value("status", "") != "completed") continue;
    if (const std::string diff = scene_mismatch(dir / "scene.toml", *pt.scene); !diff.empty()) {
      mismatched += "\n  " + pt.spec->directory + ": " + diff;
      continue;
    }
    pt.state = PointState::kept;
    pt.status = "completed";
    pt.summary = *summary;
  }
  if (!mismatched.empty())
    throw ScanError(scan.source + ": these points were completed with a different scene (the scan file's and " +
                    "any --set decide it); delete their directories to recompute them, or choose another output " +
                    "(--output):" + mismatched);
  return points;
}

Point point_on_disk(const ScanPoint& spec) {
  Point p;
  p.spec = &spec;
  const fs::path dir(spec.directory);
  const auto summary = read_json((dir / "summary.json").string());
  if (summary) p.summary = *summary;
  std::error_code ec;
  if (fs::is_directory(dir, ec) && directory_lock_held_here(spec.directory, kRunLockFile)) {
    p.state = PointState::running;
    p.status = "running";
    return p;
  }
  if (const auto outcome = read_json((dir / kPointOutcomeFile).string())) {
    p.status = outcome->value("status", "failed");
    p.message = outcome->value("message", "");
  } else if (summary) {
    // A directory of an earlier version, or a point whose scan was killed outright: the run's own word.
    p.status = summary->value("status", "failed");
    p.message = summary->value("message", "");
  } else if (fs::exists(dir / "log.txt", ec)) {
    // Started, but killed before anyone could write a word (SIGKILL, a node lost): resumable like an interruption.
    p.status = "interrupted";
    p.message = fs::exists(dir / kCheckpoint, ec) ? "killed without a record; its checkpoint stays"
                                                  : "killed without a record, before its first checkpoint";
  }
  p.state = state_of_status(p.status);
  return p;
}

std::size_t run_points(const ScanFile& scan, std::vector<Point>& points, const std::vector<std::size_t>& todo,
                       int jobs, const std::function<void()>& after_each) {
  std::size_t kept = 0;
  for (const Point& p : points) kept += p.state == PointState::kept;
  ScanProgress progress(points.size(), kept, todo.size());
  std::size_t next = 0, running = 0, finished = 0, failed = 0;
  int forwarded = 0;  // signals passed on so far
  auto ended = [&](const Point& p) {
    ++finished;
    record_outcome(p);
    if (p.state == PointState::failed) {
      ++failed;
      progress.clear();
      std::cerr << "stribeck scan: point " << p.spec->name << " " << p.status << ": " << p.message
                << " (log: " << (fs::path(p.spec->directory) / "log.txt").string() << ")\n";
    }
    if (after_each) after_each();
  };

  while (true) {
    if (g_signals > forwarded) {
      // The first signal asks the runs to stop; a second one insists.
      forwarded = g_signals;
      for (const Point& p : points)
        if (p.state == PointState::running) kill(-p.pid, forwarded > 1 ? SIGKILL : g_signal);
    }
    int status = 0;
    pid_t pid;
    while (running > 0 && (pid = waitpid(-1, &status, WNOHANG)) > 0)
      for (Point& p : points)
        if (p.state == PointState::running && p.pid == pid) {
          finish(p, status, g_signal != 0);
          --running;
          ended(p);
        }
    while (!g_signal && running < static_cast<std::size_t>(jobs) && next < todo.size()) {
      Point& p = points[todo[next++]];
      if (p.state != PointState::pending) continue;
      if (launch(scan, p)) ++running;
      else ended(p);
    }
    if (running == 0 && (g_signal || next >= todo.size())) break;
    progress.draw(finished, running, failed);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // polling keeps signals and reaping race-free
  }
  progress.finish();
  return failed;
}

}  // namespace stribeck
