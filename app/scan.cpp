#include "app/scan.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run/run_checkpoint.hpp"
#include "io/directory_lock.hpp"
#include "io/scan_file.hpp"
#include "io/scene_reader.hpp"

namespace stribeck {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kObservables[] = {"eta_r/total",      "eta_r/hydrodynamic", "eta_r/contact",
                                        "eta_r/noncontact", "N1", "N2", "microstructure/contact_number",
                                        "microstructure/sliding_fraction", "velocity/reversal_fraction"};
const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kCheckpoint = kCheckpointFile;

// ------------------------------------------------------------------------------------------------
// Signals: the handler only records; the scheduling loop forwards them to the children, which run in process
// groups of their own so that a Ctrl-C on the terminal reaches each of them exactly once, through us.

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_signals = 0;

extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_signals = g_signals + 1;
}

void install_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// ------------------------------------------------------------------------------------------------
// What is known of one point.

enum class State { pending, kept, running, completed, failed, interrupted };

struct Point {
  const ScanPoint* spec = nullptr;
  const Scene* scene = nullptr;
  State state = State::pending;
  pid_t pid = -1;
  std::string status = "not run";  // the table's word: completed, diverged, failed, interrupted, running, not run
  std::string message;
  nlohmann::json summary;  // null until read
};

std::optional<nlohmann::json> read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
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

std::string signal_name(int sig) {
  const char* name = sigabbrev_np(sig);
  return name ? std::string("SIG") + name : "signal " + std::to_string(sig);
}

// ------------------------------------------------------------------------------------------------
// The table: one column set, written as CSV and as HDF5 (one dataset per column, named as the CSV header; a
// name with slashes such as eta_r/total/mean lands in groups).

struct Column {
  enum Kind { integer, real, text };
  Column(Kind k, std::string n) : kind(k), name(std::move(n)) {}
  Kind kind;
  std::string name;
  std::vector<long long> integers;  // missing: -1 in HDF5, empty in CSV
  std::vector<bool> present;
  std::vector<double> reals;        // missing: NaN, empty in CSV
  std::vector<std::string> texts;
};

std::string shortest(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

double number_at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* k : path) {
    if (!at->is_object() || !at->contains(k)) return kNaN;
    at = &(*at)[k];
  }
  return at->is_number() ? at->get<double>() : kNaN;  // NaN was written as null
}

std::vector<Column> table_columns(const ScanFile& scan, const std::vector<Point>& points) {
  std::vector<Column> cols;
  auto text = [&](const std::string& name) -> Column& { return cols.emplace_back(Column::text, name); };
  auto real = [&](const std::string& name) -> Column& { return cols.emplace_back(Column::real, name); };

  Column& names = text("point");
  for (const Point& p : points) names.texts.push_back(p.spec->name);
  // The case comes first among the varied columns, as it varies slowest; readers take the columns between
  // point and status as the varied ones (tools/flow_curve_table.py).
  if (!scan.cases.empty()) {
    Column& cases = text("case");
    for (const Point& p : points) cases.texts.push_back(p.spec->case_name);
  }
  for (std::size_t k = 0; k < scan.varied_keys.size(); ++k) {
    const ScanColumnKind kind = scan.kinds[k];
    Column& c = cols.emplace_back(kind == ScanColumnKind::integer ? Column::integer
                                  : kind == ScanColumnKind::real  ? Column::real
                                                                  : Column::text,
                                  scan.varied_keys[k]);
    for (const Point& p : points) {
      const ScanValue& v = p.spec->values[k];
      c.integers.push_back(static_cast<long long>(v.number));
      c.present.push_back(true);
      c.reals.push_back(v.number);
      c.texts.push_back(v.label);
    }
  }
  Column& status = text("status");
  for (const Point& p : points) status.texts.push_back(p.status);
  for (const char* obs : kObservables)
    for (const char* what : {"mean", "error"}) {
      Column& c = real(std::string(obs) + "/" + what);
      for (const Point& p : points) c.reals.push_back(number_at(p.summary, {"averages", obs, what}));
    }
  auto count = [&](const std::string& name) {
    Column& c = cols.emplace_back(Column::integer, name);
    for (const Point& p : points) {
      const double s = number_at(p.summary, {name.c_str()});
      c.present.push_back(!std::isnan(s));
      c.integers.push_back(std::isnan(s) ? -1 : static_cast<long long>(s));
    }
  };
  count("steps");
  // The stiffness sweep's figures (docs/performance.md §6.4): steps per strain and how many were redone.
  Column& per_strain = real("steps_per_unit_strain");
  for (const Point& p : points) per_strain.reals.push_back(number_at(p.summary, {"steps_per_unit_strain"}));
  count("step_retries");
  // The stability criterion's figure (overlap below h_r), which the interval means of max_overlap understate.
  Column& worst = real("worst_overlap");
  for (const Point& p : points) worst.reals.push_back(number_at(p.summary, {"worst_overlap", "value"}));
  Column& wall = real("seconds/wall");
  for (const Point& p : points) wall.reals.push_back(number_at(p.summary, {"seconds", "wall"}));
  Column& message = text("message");
  for (const Point& p : points) message.texts.push_back(p.message);
  return cols;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char ch : s) out += ch == '"' ? "\"\"" : std::string(1, ch == '\n' || ch == '\r' ? ' ' : ch);
  return out + "\"";
}

void write_csv(const std::string& path, const std::vector<Column>& cols, std::size_t rows) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  for (std::size_t c = 0; c < cols.size(); ++c) out << (c ? "," : "") << csv_cell(cols[c].name);
  out << "\n";
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols.size(); ++c) {
      const Column& col = cols[c];
      std::string cell;
      if (col.kind == Column::integer && col.present[r]) cell = std::to_string(col.integers[r]);
      if (col.kind == Column::real && !std::isnan(col.reals[r])) cell = shortest(col.reals[r]);
      if (col.kind == Column::text) cell = col.texts[r];
      out << (c ? "," : "") << csv_cell(cell);
    }
    out << "\n";
  }
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  H5(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  H5(const H5&) = delete;
  H5& operator=(const H5&) = delete;
  ~H5() {
    if (id >= 0) close(id);
  }
};

void write_h5(const std::string& path, const ScanFile& scan, const std::vector<Column>& cols, std::size_t rows) {
  const H5 file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (file.id < 0) throw std::runtime_error("cannot create " + path);
  const H5 lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
  H5Pset_create_intermediate_group(lcpl.id, 1);
  const H5 str(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(str.id, H5T_VARIABLE);
  H5Tset_cset(str.id, H5T_CSET_UTF8);
  auto strings = [](const std::vector<std::string>& v) {
    std::vector<const char*> p;
    for (const auto& s : v) p.push_back(s.c_str());
    return p;
  };

  const hsize_t n = rows;
  const H5 space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  for (const Column& c : cols) {
    const hid_t file_type = c.kind == Column::integer ? H5T_STD_I64LE
                            : c.kind == Column::real  ? H5T_IEEE_F64LE
                                                      : str.id;
    const H5 ds(H5Dcreate2(file.id, c.name.c_str(), file_type, space.id, lcpl.id, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    herr_t ok = -1;
    if (ds.id >= 0 && c.kind == Column::integer)
      ok = H5Dwrite(ds.id, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.integers.data());
    if (ds.id >= 0 && c.kind == Column::real)
      ok = H5Dwrite(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.reals.data());
    if (ds.id >= 0 && c.kind == Column::text) {
      const auto p = strings(c.texts);
      ok = H5Dwrite(ds.id, str.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
    }
    if (ok < 0) throw std::runtime_error("cannot write " + path + ":/" + c.name);
  }

  auto attribute = [&](const char* name, const std::vector<std::string>& values, bool scalar) {
    const hsize_t len = values.size();
    // An empty list (a scan of cases alone varies no key) is an attribute with a null dataspace: HDF5 takes no
    // zero-length buffer.
    const bool empty = !scalar && values.empty();
    const H5 s(scalar ? H5Screate(H5S_SCALAR) : empty ? H5Screate(H5S_NULL) : H5Screate_simple(1, &len, nullptr),
               H5Sclose);
    const H5 a(H5Acreate2(file.id, name, str.id, s.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    const auto p = strings(values);
    if (a.id < 0 || (!empty && H5Awrite(a.id, str.id, p.data()) < 0))
      throw std::runtime_error("cannot write " + path + ":/@" + name);
  };
  std::vector<std::string> names;
  for (const Column& c : cols) names.push_back(c.name);
  attribute("columns", names, false);
  attribute("varied_keys", scan.varied_keys, false);
  attribute("scan_file", {scan.source}, true);
  attribute("base", {scan.base}, true);
  attribute("output", {scan.output}, true);
  // What the command line added: with the scan file, all that decides the points' scenes.
  attribute("set", scan.command_line_set, false);
  attribute("cases", scan.cases, false);
}

// Through temporary files and renames: a reader, or a crash, never sees half a table.
void write_tables(const ScanFile& scan, const std::vector<Point>& points) {
  const std::vector<Column> cols = table_columns(scan, points);
  const std::string csv = (fs::path(scan.output) / "scan.csv").string();
  const std::string h5 = (fs::path(scan.output) / "scan.h5").string();
  write_csv(csv + ".tmp", cols, points.size());
  write_h5(h5 + ".tmp", scan, cols, points.size());
  fs::rename(csv + ".tmp", csv);
  fs::rename(h5 + ".tmp", h5);
}

// ------------------------------------------------------------------------------------------------
// Children.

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

// Starts the point; on failure before the child exists, records why and returns false.
bool launch(const ScanFile& scan, Point& point) {
  const ScanPoint& p = *point.spec;
  std::error_code ec;
  fs::create_directories(p.directory, ec);
  if (ec) {
    point.state = State::failed;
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
  for (const char* stale : {"summary.json", "results.xdmf"}) fs::remove(dir / stale, ec);
  const std::string log = (fs::path(p.directory) / "log.txt").string();
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (log_fd < 0 || null_fd < 0) {
    point.state = State::failed;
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
    point.state = State::failed;
    point.status = "failed";
    point.message = std::string("cannot start a process (") + std::strerror(errno) + ")";
    return false;
  }
  setpgid(pid, pid);  // also here, so that a signal forwarded at once finds the group
  point.pid = pid;
  point.state = State::running;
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
    point.state = State::completed;
    point.status = "completed";
    point.message.clear();
    return;
  }
  if ((interrupted || said == "interrupted") && said != "diverged") {
    point.state = State::interrupted;
    point.status = "interrupted";
    point.message = WIFSIGNALED(wait_status) ? "stopped by " + signal_name(WTERMSIG(wait_status))
                                             : "stopped with exit code " + std::to_string(code);
    return;
  }
  point.state = State::failed;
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

// ------------------------------------------------------------------------------------------------
// Progress, on a terminal only.

std::string duration(double s) {
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, t / 60 % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

class ScanProgress {
 public:
  ScanProgress(std::size_t total, std::size_t kept, std::size_t to_run)
      : total_(total), kept_(kept), to_run_(to_run), enabled_(isatty(STDERR_FILENO) == 1), start_(Clock::now()) {}

  void draw(std::size_t finished, std::size_t running, std::size_t failed) {
    if (!enabled_) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string left = "time left unknown";
    if (finished > 0) left = "about " + duration(elapsed / finished * (to_run_ - finished)) + " left";
    const std::string failures = failed ? ", " + std::to_string(failed) + " failed" : "";
    std::fprintf(stderr, "\r\033[Kscan: %zu / %zu points done (%zu running%s), %s elapsed, %s", kept_ + finished,
                 total_, running, failures.c_str(), duration(elapsed).c_str(), left.c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  // Before any other line on stderr, so that it does not run into the progress line.
  void clear() {
    if (enabled_ && drawn_) std::fprintf(stderr, "\r\033[K");
  }
  void finish() {
    clear();
    drawn_ = false;
  }

 private:
  std::size_t total_, kept_, to_run_;
  bool enabled_, drawn_ = false;
  Clock::time_point start_;
};

// ------------------------------------------------------------------------------------------------

// One scan at a time per output directory: two would run the same points into the same files. The lock
// lives as long as the process.
void lock_output(const std::string& output) {
  static std::unique_ptr<DirectoryLock> held;
  try {
    held = std::make_unique<DirectoryLock>(output, ".scan.lock", "output = '" + output + "'", "stribeck scan");
  } catch (const DirectoryLockError& e) {
    throw ScanError(e.what());
  }
}

// The points with what their directories already hold. A completed point computed with other settings would
// silently stand in for this scan's, and it is never overwritten either: the user decides (ScanError).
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
    pt.state = State::kept;
    pt.status = "completed";
    pt.summary = *summary;
  }
  if (!mismatched.empty())
    throw ScanError(scan.source + ": these points were completed with a different scene (the scan file's and " +
                    "any --set decide it); delete their directories to recompute them, or choose another output " +
                    "(--output):" + mismatched);
  return points;
}

void print_plan(const ScanFile& scan, const std::vector<Point>& points, int jobs) {
  std::size_t kept = 0;
  for (const Point& p : points) kept += p.state == State::kept;
  std::cout << scan.source << ": " << points.size() << " points, " << kept << " completed, " << points.size() - kept
            << " to run, " << jobs << " at a time\n";
  for (const Point& p : points) {
    std::cout << (p.state == State::kept ? "  done  " : "  run   ") << p.spec->name << "\n";
    if (p.state == State::kept) continue;
    std::cout << "        ";
    for (const std::string& a : command_of(scan, *p.spec)) std::cout << " " << shell_quoted(a);
    std::cout << "\n";
  }
}

// Runs the pending points, `jobs` at a time, until all have ended or a signal has stopped the scan; rewrites
// the tables after every point. Returns the number of failed points.
std::size_t run_points(const ScanFile& scan, std::vector<Point>& points, int jobs, std::size_t kept) {
  ScanProgress progress(points.size(), kept, points.size() - kept);
  std::size_t next = 0, running = 0, finished = 0, failed = 0;
  int forwarded = 0;  // signals passed on so far
  auto ended = [&](const Point& p) {
    ++finished;
    if (p.state == State::failed) {
      ++failed;
      progress.clear();
      std::cerr << "stribeck scan: point " << p.spec->name << " " << p.status << ": " << p.message
                << " (log: " << (fs::path(p.spec->directory) / "log.txt").string() << ")\n";
    }
    try {
      write_tables(scan, points);
    } catch (const std::exception& e) {
      progress.clear();
      std::cerr << "stribeck scan: " << e.what() << "\n";
    }
  };
  try {
    write_tables(scan, points);  // at once, so that the table lists every point from the start
  } catch (const std::exception& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
  }

  while (true) {
    if (g_signals > forwarded) {
      // The first signal asks the runs to stop; a second one insists.
      forwarded = g_signals;
      for (const Point& p : points)
        if (p.state == State::running) kill(-p.pid, forwarded > 1 ? SIGKILL : g_signal);
    }
    int status = 0;
    pid_t pid;
    while (running > 0 && (pid = waitpid(-1, &status, WNOHANG)) > 0)
      for (Point& p : points)
        if (p.state == State::running && p.pid == pid) {
          finish(p, status, g_signal != 0);
          --running;
          ended(p);
        }
    while (!g_signal && running < static_cast<std::size_t>(jobs) && next < points.size()) {
      Point& p = points[next++];
      if (p.state != State::pending) continue;
      if (launch(scan, p)) ++running;
      else ended(p);
    }
    if (running == 0 && (g_signal || next >= points.size())) break;
    progress.draw(finished, running, failed);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // polling keeps signals and reaping race-free
  }
  progress.finish();
  return failed;
}

}  // namespace

CLI::App* add_scan_subcommand(CLI::App& app, ScanOptions& options) {
  auto* scan = app.add_subcommand("scan", "run every point of a parameter scan, N at a time, and tabulate them");
  scan->add_option("scan", options.file, "scan file (TOML): base scene, output, [set], [grid], [zip], [[case]]")
      ->required();
  scan->add_option("--jobs,-j", options.jobs, "points run at once (default: the scan file's jobs)")
      ->check(CLI::Range(1, 1024));
  scan->add_flag("--dry-run", options.dry_run, "list the points and what would run; run nothing");
  scan->add_option("--set", options.set,
                   "set a scene key at every point, after the file's [set]: section.key=value (repeatable; not a key "
                   "the scan varies)");
  scan->add_option("--output", options.output, "output directory in place of the scan file's output");
  scan->add_option("--base", options.base, "base scene in place of the scan file's base (relative to here)");
  return scan;
}

int run_scan(const ScanOptions& options) {
  ScanFile scan;
  std::vector<Scene> scenes;
  std::vector<Point> points;
  try {
    scan = read_scan_file(options.file, {options.set, options.output, options.base});
    scenes = validate_points(scan);
    points = classify(scan, scenes);
  } catch (const ScanError& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
    return 2;
  }
  const int jobs = options.jobs > 0 ? options.jobs : scan.jobs;
  if (options.dry_run) {
    print_plan(scan, points, jobs);
    return 0;
  }

  std::error_code ec;
  fs::create_directories(scan.output, ec);
  try {
    if (ec) throw ScanError("output = '" + scan.output + "': cannot create it (" + ec.message() + ")");
    lock_output(scan.output);
  } catch (const ScanError& e) {
    std::cerr << "stribeck scan: " << scan.source << ": " << e.what() << "\n";
    return 2;
  }

  install_handlers();
  const auto start = Clock::now();
  std::size_t kept = 0;
  for (const Point& p : points) kept += p.state == State::kept;
  const std::size_t failed = run_points(scan, points, jobs, kept);

  std::size_t completed = 0, unfinished = 0;
  for (const Point& p : points) {
    completed += p.state == State::completed || p.state == State::kept;
    unfinished += p.state == State::interrupted || p.state == State::pending;
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  std::cout << "scan " << scan.source << ": " << points.size() << " points, " << completed - kept << " run now, "
            << kept << " already completed, " << failed << " failed";
  if (unfinished) std::cout << ", " << unfinished << " not finished";
  std::cout << " (" << duration(seconds) << ")\n"
            << "table: " << (fs::path(scan.output) / "scan.csv").string() << ", "
            << (fs::path(scan.output) / "scan.h5").string() << "\n";
  if (g_signal) {
    std::cerr << "stribeck scan: stopped by " << signal_name(g_signal)
              << "; completed points are kept, run the scan again to finish the others\n";
    return 128 + g_signal;
  }
  return failed ? 3 : 0;
}

}  // namespace stribeck
