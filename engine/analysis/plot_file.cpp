#include "engine/analysis/plot_file.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <vector>

#include "engine/common/error.h"

extern char** environ;

namespace brisance::analysis {

namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text, const std::string& option) {
  std::ofstream f(path, std::ios::binary);
  if (!(f << text) || !(f.flush()))
    throw InputError(option, "cannot write " + path.string() + ": " + std::strerror(errno));
}

/// Runs argv[0] (looked up on PATH) with `argv`, stdout to /dev/null; returns its exit status,
/// or -errno when it could not be started.
int spawn_and_wait(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int started = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -started;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -errno;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

void write_plot(const fs::path& path, const std::string& svg, const std::string& option) {
  const std::string ext = path.extension().string();
  if (ext == ".svg") {
    write_text(path, svg, option);
    return;
  }
  if (ext != ".png")
    throw InputError(option, path.string() + ": a plot file ends in .svg or .png");
  // Absolute paths, so that no name can start with '-' and be read as an option.
  std::error_code ec;
  const fs::path target = fs::absolute(path, ec);
  const fs::path svg_path = target.string() + ".svg";
  write_text(svg_path, svg, option);
  const int status = spawn_and_wait({"rsvg-convert", "--format", "png", "--output", target.string(), svg_path.string()});
  if (status == 0) {
    fs::remove(svg_path, ec);
    return;
  }
  const std::string why = status == -ENOENT ? "rsvg-convert is not installed (Debian package librsvg2-bin)"
                          : status < 0      ? std::string("rsvg-convert could not be started: ") + std::strerror(-status)
                                            : "rsvg-convert failed (exit " + std::to_string(status) + ")";
  throw InputError(option, why + "; the plot is in " + svg_path.string());
}

}  // namespace brisance::analysis
