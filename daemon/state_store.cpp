#include "daemon/state_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <nlohmann/json.hpp>

namespace imud {
namespace {

constexpr const char* kFormat = "imud-estimator-state";
constexpr int kFormatVersion = 1;

[[noreturn]] void throw_errno(const std::string& what) {
    throw std::system_error(errno, std::generic_category(), what);
}

void mkdir_p(const std::string& dir) {
    std::string partial;
    std::stringstream ss(dir);
    std::string part;
    if (!dir.empty() && dir[0] == '/') partial = "/";
    while (std::getline(ss, part, '/')) {
        if (part.empty()) continue;
        partial += part + "/";
        if (mkdir(partial.c_str(), 0750) != 0 && errno != EEXIST) throw_errno("mkdir " + partial);
    }
}

// Stable ids contain '/' and ':' (paths, URIs); the file name keeps them readable but safe.
std::string file_name(const std::string& id) {
    std::string out;
    for (char c : id) {
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '-' || c == '_' || c == '.';
        out += ok ? c : '_';
    }
    return out + ".json";
}

}  // namespace

StateStore::StateStore(std::string dir) : dir_(std::move(dir)) { mkdir_p(dir_); }

std::string StateStore::path_for(const std::string& stable_id) const {
    return dir_ + "/" + file_name(stable_id);
}

void StateStore::save(const std::string& stable_id, const est::State& state,
                      const std::string& method, const std::string& device_state) {
    if (is_protected(stable_id)) return;  // load() said so once; the device status keeps saying it
    nlohmann::json doc = {{"format", kFormat},
                          {"version", kFormatVersion},
                          {"stable_id", stable_id},
                          {"method", method},
                          {"estimator", est::state_to_json(state)}};
    if (!device_state.empty()) doc["device"] = device_state;
    std::lock_guard write_lock(write_mu_);
    const nlohmann::json cal = cached_calibration(stable_id);
    if (!cal.is_null()) doc["calibration"] = cal;
    write_doc(stable_id, doc);
}

void StateStore::write_doc(const std::string& stable_id, const nlohmann::json& doc) {
    const std::string text = doc.dump() + "\n";
    const std::string final_path = path_for(stable_id);
    const std::string tmp = final_path + ".tmp";
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0640);
    if (fd < 0) throw_errno("open " + tmp);
    std::size_t off = 0;
    while (off < text.size()) {
        ssize_t n = ::write(fd, text.data() + off, text.size() - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            int e = errno;
            ::close(fd);
            errno = e;
            throw_errno("write " + tmp);
        }
        off += static_cast<std::size_t>(n);
    }
    if (::fsync(fd) != 0) {
        int e = errno;
        ::close(fd);
        errno = e;
        throw_errno("fsync " + tmp);
    }
    ::close(fd);
    if (::rename(tmp.c_str(), final_path.c_str()) != 0) throw_errno("rename " + tmp);
    // The rename is durable only once the directory entry is.
    int dfd = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

// A state file is a few kB; anything far larger is not one of ours (and is not read whole).
constexpr std::size_t kMaxStateBytes = 1 << 20;

std::string file_type_name(mode_t m) {
    if (S_ISDIR(m)) return "a directory";
    if (S_ISFIFO(m)) return "a FIFO";
    if (S_ISSOCK(m)) return "a socket";
    if (S_ISCHR(m)) return "a character device";
    if (S_ISBLK(m)) return "a block device";
    return "not a regular file";
}

bool StateStore::is_protected(const std::string& stable_id) const {
    std::lock_guard lock(mu_);
    return protected_.count(stable_id) != 0;
}

// The file's bytes; nullopt with `problem` empty when there is none. O_NONBLOCK: opening a
// FIFO must not wait for a writer; fstat then refuses anything but a regular file.
std::optional<std::string> StateStore::read_file(const std::string& stable_id,
                                                 std::string* problem) {
    const std::string path = path_for(stable_id);
    auto unreadable = [&](const std::string& why) -> std::optional<std::string> {
        {
            std::lock_guard lock(mu_);
            protected_.insert(stable_id);
        }
        *problem = path + ": " + why + "; ignored, and it will not be overwritten";
        return std::nullopt;
    };
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) {
        if (errno == ENOENT) return std::nullopt;
        return unreadable(std::string("cannot read it: ") + std::strerror(errno));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const mode_t mode = st.st_mode;
        ::close(fd);
        return unreadable("is " + file_type_name(mode) + ", not a state file");
    }
    std::string text;
    char buf[8192];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int e = errno;
            ::close(fd);
            return unreadable(std::string("cannot read it: ") + std::strerror(e));
        }
        if (n == 0) break;
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > kMaxStateBytes) {
            ::close(fd);
            *problem = path + ": larger than " + std::to_string(kMaxStateBytes) +
                       " bytes, not a state file; ignored";
            return std::nullopt;
        }
    }
    ::close(fd);
    return text;
}

// The parsed file when it is one of ours for this id, else null.
nlohmann::json StateStore::read_doc(const std::string& stable_id) {
    std::string why;
    const auto text = read_file(stable_id, &why);
    if (!text) return nullptr;
    nlohmann::json doc = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
    if (!doc.is_object() || doc.value("format", "") != kFormat ||
        doc.value("version", 0) != kFormatVersion || doc.value("stable_id", "") != stable_id)
        return nullptr;
    return doc;
}

nlohmann::json StateStore::load_calibration(const std::string& stable_id) {
    const nlohmann::json doc = read_doc(stable_id);
    nlohmann::json cal = doc.is_object() ? doc.value("calibration", nlohmann::json()) : nullptr;
    std::lock_guard lock(mu_);
    calibration_[stable_id] = cal;
    return cal;
}

// What the file holds unless load_calibration or save_calibration said so already.
nlohmann::json StateStore::cached_calibration(const std::string& stable_id) {
    {
        std::lock_guard lock(mu_);
        const auto it = calibration_.find(stable_id);
        if (it != calibration_.end()) return it->second;
    }
    return load_calibration(stable_id);
}

void StateStore::save_calibration(const std::string& stable_id, const nlohmann::json& calibration) {
    if (is_protected(stable_id))
        throw std::runtime_error(path_for(stable_id) + " could not be read; not overwritten");
    std::lock_guard write_lock(write_mu_);
    nlohmann::json doc = read_doc(stable_id);
    if (!doc.is_object())
        doc = {{"format", kFormat}, {"version", kFormatVersion}, {"stable_id", stable_id}};
    if (calibration.is_null())
        doc.erase("calibration");
    else
        doc["calibration"] = calibration;
    write_doc(stable_id, doc);
    std::lock_guard lock(mu_);
    calibration_[stable_id] = calibration;
}

std::string StateStore::load_device(const std::string& stable_id) {
    std::string why;
    const auto text = read_file(stable_id, &why);
    if (!text) return {};
    const nlohmann::json doc = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
    if (!doc.is_object() || doc.value("format", "") != kFormat ||
        doc.value("version", 0) != kFormatVersion || doc.value("stable_id", "") != stable_id)
        return {};
    const auto it = doc.find("device");
    return it != doc.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::optional<est::State> StateStore::load(const std::string& stable_id, std::string* problem) {
    std::string why;
    const auto text = read_file(stable_id, &why);
    auto bad = [&](const std::string& reason) -> std::optional<est::State> {
        if (problem) *problem = path_for(stable_id) + ": " + reason + "; ignored";
        return std::nullopt;
    };
    if (!text) {
        if (problem) *problem = why;
        return std::nullopt;
    }
    nlohmann::json doc = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.is_object()) return bad("not a JSON object (corrupt)");
    try {
        if (doc.value("format", "") != kFormat) return bad("not an imud state file");
        if (doc.value("version", 0) != kFormatVersion)
            return bad("unsupported version " + doc.value("version", nlohmann::json()).dump());
        if (doc.value("stable_id", "") != stable_id)
            return bad("belongs to device '" + doc.value("stable_id", "") + "'");
        if (!doc.contains("estimator")) {
            // A calibration stored before the device had any estimator state to save.
            if (doc.contains("calibration")) return std::nullopt;
            return bad("no estimator state");
        }
        return est::state_from_json(doc["estimator"]);
    } catch (const std::exception& e) {
        // A wrongly typed field or a state the estimator refuses: the file is not ours to trust.
        return bad(std::string("rejected: ") + e.what());
    }
}

}  // namespace imud
