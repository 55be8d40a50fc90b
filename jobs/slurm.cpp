#include "jobs/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace ballast::jobs {

std::string CommandResult::message() const {
  std::string text = err.empty() ? out : err;
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text.empty() ? "exit status " + std::to_string(status) : text;
}

CommandResult run_command(const std::vector<std::string>& argv, std::chrono::milliseconds timeout) {
  CommandResult result;
  if (argv.empty()) {
    result.err = "no command";
    return result;
  }
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0) {
    result.err = std::string("cannot start ") + argv[0] + ": " + std::strerror(errno);
    return result;
  }
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    result.err = std::string("cannot start ") + argv[0] + ": " + std::strerror(errno);
    return result;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    const int null_in = ::open("/dev/null", O_RDONLY);
    if (null_in >= 0) ::dup2(null_in, 0);
    ::dup2(out_pipe[1], 1);
    ::dup2(err_pipe[1], 2);
    ::execvp(args[0], args.data());
    const char text[] = "cannot execute the command\n";
    [[maybe_unused]] const auto ignored = ::write(2, text, sizeof text - 1);
    ::_exit(127);
  }
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (pid < 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    result.err = std::string("cannot start ") + argv[0] + ": " + std::strerror(errno);
    return result;
  }
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_pipes = 2;
  bool timed_out = false, broken = false;
  while (open_pipes > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    if (::poll(fds, 2, static_cast<int>(left.count())) < 0 && errno != EINTR) {
      broken = true;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) == 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[k].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[k]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[k].fd);
        fds[k].fd = -1;
        --open_pipes;
      }
    }
  }
  for (pollfd& f : fds) {
    if (f.fd >= 0) ::close(f.fd);
  }
  if (timed_out || broken) ::kill(pid, SIGKILL);
  // Reaped without blocking past the deadline: a child that closed its pipes may still run.
  int status = 0;
  pid_t reaped = 0;
  for (;;) {
    reaped = ::waitpid(pid, &status, WNOHANG);
    if (reaped < 0 && errno == EINTR) continue;
    if (reaped != 0) break;
    if (std::chrono::steady_clock::now() >= deadline && !timed_out) {
      timed_out = true;
      ::kill(pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (timed_out) {
    result.timed_out = true;
    result.err = argv[0] + " did not answer within " + std::to_string(timeout.count() / 1000) + " s";
    return result;
  }
  if (reaped < 0 || broken) {
    result.err = "lost track of " + argv[0] + ": " + std::strerror(errno);
    return result;
  }
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (result.status == 127 && result.out.empty()) result.err = "cannot execute " + argv[0] + ": not installed?";
  return result;
}

std::string parse_sbatch_job_id(const std::string& out) {
  std::string id;
  for (char c : out) {
    if (c < '0' || c > '9') break;
    id += c;
  }
  if (id.empty()) throw std::runtime_error("sbatch answered no job id: '" + out + "'");
  return id;
}

namespace {

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(line);
  while (std::getline(in, part, separator)) parts.push_back(part);
  if (!line.empty() && line.back() == separator) parts.emplace_back();
  return parts;
}

// "123_[4-6,9%2]" -> 123_4, 123_5, 123_6, 123_9; "123_7" -> itself.
std::vector<std::string> unfold_array_id(const std::string& id) {
  const auto open = id.find("_[");
  if (open == std::string::npos) return {id};
  const std::string job = id.substr(0, open);
  std::string ranges = id.substr(open + 2);
  ranges = ranges.substr(0, ranges.find_first_of("%]"));
  std::vector<std::string> ids;
  for (const std::string& range : split(ranges, ',')) {
    const auto dash = range.find('-');
    try {
      const long first = std::stol(range.substr(0, dash));
      const long last = dash == std::string::npos ? first : std::stol(range.substr(dash + 1));
      for (long t = first; t <= last && t - first < 100000; ++t) ids.push_back(job + "_" + std::to_string(t));
    } catch (const std::exception&) {
      // Not a range squeue prints: leave it out rather than guess.
    }
  }
  return ids;
}

}  // namespace

std::map<std::string, SlurmTask> parse_squeue(const std::string& out) {
  std::map<std::string, SlurmTask> tasks;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split(line, '|');
    if (f.size() < 5) continue;
    for (const std::string& id : unfold_array_id(f[0])) {
      // squeue prints "(null)" or "n/a" for a pending task's node.
      const std::string node = f[3] == "(null)" || f[3] == "n/a" ? "" : f[3];
      tasks[id] = SlurmTask{id, f[1], f[2], node, f[4] == "None" ? "" : f[4]};
    }
  }
  return tasks;
}

std::optional<SlurmTask> parse_scontrol_job(const std::string& out) {
  std::istringstream in(out);
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  std::map<std::string, std::string> fields;
  std::istringstream words(line);
  std::string word;
  while (words >> word) {
    const auto eq = word.find('=');
    if (eq != std::string::npos) fields.emplace(word.substr(0, eq), word.substr(eq + 1));
  }
  if (!fields.count("JobState")) return std::nullopt;
  SlurmTask task;
  task.id = fields.count("ArrayJobId") && fields.count("ArrayTaskId")
                ? fields["ArrayJobId"] + "_" + fields["ArrayTaskId"]
                : fields["JobId"];
  task.name = fields["JobName"];
  task.state = fields["JobState"];
  task.node = fields["NodeList"] == "(null)" ? "" : fields["NodeList"];
  task.reason = fields["Reason"] == "None" ? "" : fields["Reason"];
  return task;
}

GoneTaskDecision decide_gone_task(const std::optional<SlurmTask>& final_state, bool fresh_checkpoint,
                                  int failures_so_far, int max_failures, const std::string& log_tail) {
  GoneTaskDecision d;
  const std::string state = final_state ? final_state->state : "";
  std::string how = final_state ? "ended " + state : "left the queue (Slurm no longer knows the task)";
  if (final_state && !final_state->reason.empty()) how += " (" + final_state->reason + ")";
  how += " without a result";
  if (state == "TIMEOUT") {
    if (fresh_checkpoint) {
      d.requeue = true;
      d.error = "the Slurm task hit its time limit; the run resumes from the checkpoint it wrote";
      return d;
    }
    d.error = "the Slurm task hit its time limit before it wrote a checkpoint, so another attempt would time "
              "out again: raise --slurm-time or lower --checkpoint-interval";
  } else {
    const int failures = failures_so_far + 1;
    d.count_failure = true;
    d.requeue = failures < max_failures;
    d.error = "the Slurm task " + how + ", " + std::to_string(failures) + " time(s) of " +
              std::to_string(max_failures) + " allowed";
  }
  if (!d.requeue && !log_tail.empty()) d.error += "; its log ends: " + log_tail;
  return d;
}

std::string file_tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  std::string line;
  while (std::getline(in, line)) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const std::string& l : last) out += (out.empty() ? "" : " | ") + l;
  return out;
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

}  // namespace ballast::jobs
