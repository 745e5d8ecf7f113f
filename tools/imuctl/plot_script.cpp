#include "tools/imuctl/plot_script.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <system_error>

#include "tools/imuctl/commands.hpp"

namespace imuctl {

namespace fs = std::filesystem;

fs::path find_plot_script(const std::string& given, const char* env, const char* file) {
    if (!given.empty()) return given;
    if (const char* e = std::getenv(env); e != nullptr && *e != '\0') return e;
    const std::string rel = std::string("tools/") + file;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    std::vector<fs::path> candidates{rel};
    if (!ec)
        for (fs::path d = exe.parent_path(); !d.empty() && d != d.root_path();
             d = d.parent_path()) {
            candidates.push_back(d / rel);
            candidates.push_back(d / "share/imud" / file);
        }
    for (const auto& c : candidates)
        if (fs::is_regular_file(c, ec)) return c;
    throw Failure(kInputError, "cannot find " + rel + "; pass --plot-script PATH");
}

void run_plot_script(const fs::path& script, const std::vector<std::string>& args) {
    std::vector<std::string> all{"/usr/bin/python3", script.string()};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::cout.flush();
    const pid_t pid = fork();
    if (pid < 0) throw Failure(kInputError, "fork failed for the plot script");
    if (pid == 0) {
        execv(argv[0], argv.data());
        std::perror("imuctl: /usr/bin/python3");
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw Failure(kInputError, "the plot script " + script.string() + " failed");
}

}  // namespace imuctl
