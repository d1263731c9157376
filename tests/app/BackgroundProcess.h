#pragma once
// A program the window and cluster tests run in the background, its output in a log: every wait
// blocks on a condition (poll on the process's pidfd and an inotify watch of its log's folder, or of
// a file's), with a generous deadline for slow machines, never on a timer.

#include <poll.h>
#include <sys/inotify.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace cw::test {

namespace fs = std::filesystem;

using Clock = std::chrono::steady_clock;
inline constexpr std::chrono::seconds kDeadline{120};

inline std::string readText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

// An executable (citywall by default) running in the background, its output going to a log file.
class CitywallProcess {
public:
    CitywallProcess(const std::vector<std::string>& arguments, fs::path log, const std::string& executable = CW_CITYWALL_EXE)
        : m_log(std::move(log)) {
        m_pid = ::fork();
        if (m_pid == 0) {
            std::FILE* out = std::freopen(m_log.c_str(), "w", stdout);
            if (!out || ::dup2(::fileno(stdout), STDERR_FILENO) < 0) ::_exit(127);
            std::vector<char*> argv{const_cast<char*>(executable.c_str())};
            for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
            argv.push_back(nullptr);
            ::execv(executable.c_str(), argv.data());
            ::_exit(127);
        }
        // Woken by the kernel, never by a timer: the pidfd becomes readable when the process
        // ends, the inotify descriptor when it writes to its log (which freopen created).
        m_pidfd = static_cast<int>(::syscall(SYS_pidfd_open, m_pid, 0));
        m_inotify = ::inotify_init1(IN_CLOEXEC);
        if (m_inotify >= 0) ::inotify_add_watch(m_inotify, m_log.parent_path().c_str(), IN_MODIFY | IN_CREATE);
    }
    ~CitywallProcess() {
        if (m_pid > 0 && !m_exitCode) {
            ::kill(m_pid, SIGKILL);
            ::waitpid(m_pid, nullptr, 0);
        }
        if (m_pidfd >= 0) ::close(m_pidfd);
        if (m_inotify >= 0) ::close(m_inotify);
    }
    CitywallProcess(const CitywallProcess&) = delete;
    CitywallProcess& operator=(const CitywallProcess&) = delete;

    std::string log() const { return readText(m_log); }
    pid_t pid() const { return m_pid; }

    // The first log line matching `pattern` (its groups), once it is there; nothing by the deadline
    // or when the process ended without it.
    std::optional<std::smatch> awaitLine(const std::regex& pattern) {
        const auto deadline = Clock::now() + kDeadline;
        while (Clock::now() < deadline) {
            m_text = log();
            std::smatch match;
            if (std::regex_search(m_text, match, pattern)) return match;
            if (exited()) return std::nullopt;
            awaitEvent(deadline);
        }
        return std::nullopt;
    }

    // Once `file` exists (its folder must exist: it is watched), or false by the deadline or when
    // the process ended without it.
    bool awaitFile(const fs::path& file) {
        if (m_inotify >= 0) ::inotify_add_watch(m_inotify, file.parent_path().c_str(), IN_CREATE | IN_MOVED_TO);
        const auto deadline = Clock::now() + kDeadline;
        while (Clock::now() < deadline) {
            if (fs::exists(file)) return true;
            if (exited()) return fs::exists(file);
            awaitEvent(deadline);
        }
        return false;
    }

    std::optional<int> awaitExit() {
        const auto deadline = Clock::now() + kDeadline;
        while (Clock::now() < deadline && !exited()) awaitEvent(deadline);
        return m_exitCode;
    }

private:
    // Blocks until the process ends or its log's folder changes, or the deadline passes.
    void awaitEvent(Clock::time_point deadline) {
        pollfd fds[2] = {{m_pidfd, POLLIN, 0}, {m_inotify, POLLIN, 0}};
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (::poll(fds, 2, static_cast<int>(std::max<long long>(0, left))) > 0 && (fds[1].revents & POLLIN)) {
            char events[4096];
            [[maybe_unused]] const ssize_t drained = ::read(m_inotify, events, sizeof events);
        }
    }

    bool exited() {
        if (m_exitCode) return true;
        int status = 0;
        if (::waitpid(m_pid, &status, WNOHANG) != m_pid) return false;
        m_exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        return true;
    }

    fs::path m_log;
    pid_t m_pid = -1;
    int m_pidfd = -1, m_inotify = -1;
    std::optional<int> m_exitCode;
    std::string m_text;  // what awaitLine's match points into
};

}  // namespace cw::test
