#include "app/slurm_jobs.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "io/json_file.hpp"

extern char** environ;

namespace stribeck {
namespace {

namespace fs = std::filesystem;

std::string slurp_and_remove(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  in.close();
  std::error_code ec;
  fs::remove(path, ec);
  return s.str();
}

std::string temporary_file() {
  std::string name = (fs::temp_directory_path() / "stribeck-command-XXXXXX").string();
  const int fd = mkstemp(name.data());
  if (fd >= 0) ::close(fd);
  return fd >= 0 ? name : "/dev/null";
}

}  // namespace

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / program;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate.string();
  }
  return "";
}

CommandResult run_command(const std::vector<std::string>& argv) {
  CommandResult result;
  const bool found = !argv.empty() && (argv[0].find('/') != std::string::npos ? ::access(argv[0].c_str(), X_OK) == 0
                                                                             : !find_on_path(argv[0]).empty());
  if (!found) return result;
  // Files, not pipes: a chatty command cannot then block on a full pipe while we wait for it.
  const std::string out = temporary_file(), err = temporary_file();
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_TRUNC, 0600);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc == 0) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    result.started = true;
    result.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  result.out = slurp_and_remove(out);
  result.err = slurp_and_remove(err);
  return result;
}

std::vector<SlurmSubmission> read_submissions(const std::string& output) {
  std::vector<SlurmSubmission> all;
  std::error_code ec;
  for (fs::directory_iterator it(fs::path(output) / "slurm", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("submission-", 0) != 0) continue;
    SlurmSubmission s;
    s.number = std::atoi(name.c_str() + 11);
    if (s.number <= 0) continue;
    s.directory = it->path().string();
    std::ifstream points(it->path() / "points.txt");
    for (std::size_t k; points >> k;) s.points.push_back(k);
    std::ifstream record(it->path() / "submission.json");
    const nlohmann::json j = nlohmann::json::parse(record, nullptr, false);
    if (j.is_object()) {
      s.array_job = j.value("array_job", "");
      s.collect_job = j.value("collect_job", "");
    }
    all.push_back(s);
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.number < b.number; });
  return all;
}

SlurmSubmission next_submission(const std::string& output) {
  const auto all = read_submissions(output);
  SlurmSubmission s;
  s.number = all.empty() ? 1 : all.back().number + 1;
  s.directory = (fs::path(output) / "slurm" / ("submission-" + std::to_string(s.number))).string();
  return s;
}

void write_submission(const SlurmSubmission& s) {
  std::error_code ec;
  fs::create_directories(s.directory, ec);
  if (ec) throw std::runtime_error("cannot create " + s.directory + " (" + ec.message() + ")");
  const std::string list = (fs::path(s.directory) / "points.txt").string();
  std::ofstream points(list, std::ios::trunc);
  for (std::size_t k : s.points) points << k << "\n";
  points.close();
  if (!points) throw std::runtime_error("cannot write " + list);
  write_json_file((fs::path(s.directory) / "submission.json").string(),
                  {{"array_job", s.array_job}, {"collect_job", s.collect_job}, {"points", s.points}});
}

std::map<std::string, std::string> queue_states(const std::vector<std::string>& job_ids) {
  std::map<std::string, std::string> states;
  std::string list;
  for (const std::string& id : job_ids)
    if (!id.empty()) list += (list.empty() ? "" : ",") + id;
  if (list.empty()) return states;
  // -r: one line per array task, pending ones too. squeue refuses the whole list when one id has left its
  // records, so each job is asked on its own.
  for (std::size_t start = 0; start < list.size();) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string id = list.substr(start, comma - start);
    start = comma + 1;
    const CommandResult r = run_command({"squeue", "--noheader", "--array", "--jobs", id, "--format", "%i %T"});
    if (!r.started || r.code != 0) continue;
    std::istringstream lines(r.out);
    for (std::string task, state; lines >> task >> state;) states[task] = state;
  }
  return states;
}

}  // namespace stribeck
