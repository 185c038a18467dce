#include "app/scan_slurm.hpp"

#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "io/directory_lock.hpp"

namespace stribeck {
namespace {

namespace fs = std::filesystem;

// A job name from the output directory's name: plain characters, so that squeue's columns stay readable.
std::string job_name(const ScanFile& scan, const char* prefix) {
  std::string stem = fs::path(scan.output).lexically_normal().filename().string();
  if (stem.empty() || stem == ".") stem = fs::path(scan.output).lexically_normal().parent_path().filename().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
  return std::string(prefix) + stem.substr(0, 40);
}

// The lines every job of the scan shares: where it runs, and what the [slurm] section asks of the cluster.
void common_lines(std::ostream& out, const ScanFile& scan, const SlurmScriptContext& context) {
  const SlurmSettings& s = scan.slurm;
  out << "#SBATCH --chdir=" << context.working_directory << "\n";
  if (!s.partition.empty()) out << "#SBATCH --partition=" << s.partition << "\n";
  if (!s.account.empty()) out << "#SBATCH --account=" << s.account << "\n";
  for (const std::string& line : s.sbatch_lines) out << "#SBATCH " << line << "\n";
}

// `launcher` runs the binary ("srun ..."), or is empty.
std::string command_line(const SlurmScriptContext& context, const std::string& launcher, const std::string& last) {
  std::string line = "exec " + (launcher.empty() ? "" : launcher + " ") + shell_quoted(context.binary) + " scan";
  for (const std::string& a : context.scan_arguments) line += " " + shell_quoted(a);
  return line + " " + last + "\n";
}

std::string job_id_of(const std::string& parsable) {
  // sbatch --parsable prints "id" or "id;cluster".
  std::string id = parsable.substr(0, parsable.find(';'));
  while (!id.empty() && std::isspace(static_cast<unsigned char>(id.back()))) id.pop_back();
  return id;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

// Two jobs of one scan at once could run one point twice into the same directory.
std::string still_queued(const std::vector<SlurmSubmission>& submissions) {
  for (const SlurmSubmission& s : submissions) {
    const auto states = queue_states({s.array_job, s.collect_job});
    if (!states.empty())
      return "Slurm job " + s.array_job + " of this scan (" + s.directory + ") is still queued or running; wait " +
             "for it and its collecting job " + s.collect_job + " to end, or cancel them (scancel " + s.array_job +
             " " + s.collect_job + "), then submit again";
  }
  return "";
}

}  // namespace

std::string array_job_script(const ScanFile& scan, const SlurmSubmission& submission, const SlurmScriptContext& context) {
  const SlurmSettings& s = scan.slurm;
  const fs::path dir(submission.directory);
  std::ostringstream out;
  out << "#!/bin/sh\n"
      << "# stribeck scan " << scan.source << ", submission " << submission.number << ": one task per point not done\n"
      << "# when it was submitted; task i runs the point whose index is on line i + 1 of points.txt.\n"
      << "#SBATCH --job-name=" << job_name(scan, "stribeck-") << "\n"
      << "#SBATCH --array=0-" << submission.points.size() - 1;
  if (s.throttle > 0) out << "%" << s.throttle;
  out << "\n#SBATCH --output=" << (dir / "task-%a.log").string() << "\n"
      << "#SBATCH --cpus-per-task=" << s.cpus_per_point << "\n";
  if (!s.time.empty()) out << "#SBATCH --time=" << s.time << "\n";
  if (!s.memory_per_point.empty()) out << "#SBATCH --mem=" << s.memory_per_point << "\n";
  // To the job step, which is the scan itself: it passes the signal on to the point's run, which checkpoints
  // and stops, and the next submission resumes it. So does `scancel --signal=TERM`; the batch shell is srun,
  // which forwards a signal sent to it (scancel --batch) to the step as well.
  out << "#SBATCH --signal=TERM@" << s.signal_seconds << "\n";
  common_lines(out, scan, context);
  out << "point=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << shell_quoted((dir / "points.txt").string()) << ")\n"
      << command_line(context, "srun --ntasks=1 --cpus-per-task=" + std::to_string(s.cpus_per_point),
                      "--point \"$point\"");
  return out.str();
}

std::string collect_job_script(const ScanFile& scan, const SlurmSubmission& submission,
                               const SlurmScriptContext& context) {
  std::ostringstream out;
  out << "#!/bin/sh\n"
      << "# stribeck scan " << scan.source << ", submission " << submission.number << ": the table and the picture\n"
      << "# of every point, once the tasks of the job array have ended (submitted with --dependency=afterany).\n"
      << "#SBATCH --job-name=" << job_name(scan, "stribeck-collect-") << "\n"
      << "#SBATCH --output=" << (fs::path(submission.directory) / "collect.log").string() << "\n"
      << "#SBATCH --cpus-per-task=1\n";
  if (!scan.slurm.time.empty()) out << "#SBATCH --time=10\n";  // reading the points' summaries takes seconds
  common_lines(out, scan, context);
  out << command_line(context, "", "--collect");
  return out.str();
}

int submit_scan_to_slurm(const ScanOptions& options, const ScanFile& scan, const std::vector<Point>& points) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].state != PointState::kept) todo.push_back(i);
  if (todo.empty()) {
    std::cout << "scan " << scan.source << ": all " << points.size() << " points completed; nothing to submit "
              << "(--collect writes the table)\n";
    return 0;
  }
  const std::vector<SlurmSubmission> earlier = read_submissions(scan.output);
  std::error_code ec;
  try {
    if (const std::string queued = still_queued(earlier); !queued.empty()) throw ScanError(queued);
    if (fs::is_directory(scan.output, ec) && directory_lock_held_here(scan.output, ".scan.lock"))
      throw ScanError("output = '" + scan.output + "': a stribeck scan is running its points here; wait for it to end");
  } catch (const ScanError& e) {
    std::cerr << "stribeck scan: " << scan.source << ": " << e.what() << "\n";
    return 2;
  }

  SlurmSubmission submission = next_submission(scan.output);
  submission.points = todo;
  SlurmScriptContext context;
  context.binary = fs::read_symlink("/proc/self/exe", ec).string();
  context.working_directory = fs::current_path(ec).string();
  context.scan_arguments = scan_arguments(options);
  submission.directory = fs::absolute(submission.directory, ec).lexically_normal().string();
  const fs::path dir(submission.directory);
  try {
    write_submission(submission);
    write_text(dir / "array.sbatch", array_job_script(scan, submission, context));
    write_text(dir / "collect.sbatch", collect_job_script(scan, submission, context));
  } catch (const std::exception& e) {
    std::cerr << "stribeck scan: " << scan.source << ": " << e.what() << "\n";
    return 2;
  }
  const std::string array = (dir / "array.sbatch").string(), collect = (dir / "collect.sbatch").string();
  std::cout << "scan " << scan.source << ": " << points.size() << " points, " << points.size() - todo.size()
            << " completed, " << todo.size() << " to run as a Slurm job array (" << array << ")\n";

  if (find_on_path("sbatch").empty()) {
    std::cout << "sbatch is not on PATH: the job scripts are written; on a machine that submits to the cluster run\n"
              << "  jobid=$(sbatch --parsable " << shell_quoted(array) << ")\n"
              << "  sbatch --dependency=afterany:$jobid " << shell_quoted(collect) << "\n";
    return 0;
  }
  const CommandResult submitted = run_command({"sbatch", "--parsable", array});
  submission.array_job = job_id_of(submitted.out);
  if (submitted.code != 0 || submission.array_job.empty()) {
    std::cerr << "stribeck scan: sbatch " << array << " failed (exit code " << submitted.code << "): " << submitted.err;
    return 1;
  }
  const CommandResult after =
      run_command({"sbatch", "--parsable", "--dependency=afterany:" + submission.array_job, collect});
  submission.collect_job = job_id_of(after.out);
  try {
    write_submission(submission);
  } catch (const std::exception& e) {
    std::cerr << "stribeck scan: " << e.what() << "\n";
  }
  std::cout << "submitted job array " << submission.array_job << ": " << todo.size() << " tasks";
  if (scan.slurm.throttle > 0) std::cout << ", at most " << scan.slurm.throttle << " at once";
  std::cout << "\n";
  if (after.code != 0 || submission.collect_job.empty()) {
    std::cerr << "stribeck scan: sbatch " << collect << " failed (exit code " << after.code << "): " << after.err
              << "stribeck scan: collect the table with --collect once the tasks have ended\n";
    return 1;
  }
  std::cout << "collecting job " << submission.collect_job << " (after the array)\n"
            << "follow it with: " << shell_quoted(context.binary) << " scan";
  for (const std::string& a : context.scan_arguments) std::cout << " " << shell_quoted(a);
  std::cout << " --status\n";
  return 0;
}

}  // namespace stribeck
