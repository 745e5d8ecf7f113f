// Saves and restores each device's estimator state under the state directory, keyed by the
// device's stable id. Writes are atomic (temp file, fsync, rename, fsync of the directory) so a
// crash leaves either the old or the new file, never a torn one.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "estimator/state.hpp"

namespace imud {

class StateStore {
public:
    explicit StateStore(std::string dir);  ///< creates the directory if missing (mode 0750)

    /// Throws std::system_error on an I/O failure (the caller reports it and carries on).
    /// Does nothing for an id whose file load() could not read (see load).
    /// `device_state` (Device::saved_state(), opaque) is kept under "device" when not empty.
    void save(const std::string& stable_id, const est::State& state, const std::string& method,
              const std::string& device_state = {});
    /// The "device" text of the file, "" when there is none or the file is not a good one
    /// (load() says why).
    std::string load_device(const std::string& stable_id);

    /// nullopt when there is no file. A corrupt or foreign file yields nullopt and `problem`
    /// says why; it is never fatal and never blocks (a FIFO or device node is refused, not
    /// opened for reading). A file that could not be read at all (permissions, a directory or
    /// FIFO in its place) is remembered: save() then leaves it alone instead of overwriting it.
    std::optional<est::State> load(const std::string& stable_id, std::string* problem);

    /// The file's "calibration" object (daemon/calibration_store), null when there is none
    /// or the file is not a good one.
    nlohmann::json load_calibration(const std::string& stable_id);
    /// Writes `calibration` (null: removes it) into the file, keeping the estimator state;
    /// save() keeps it too. Throws std::system_error like save().
    void save_calibration(const std::string& stable_id, const nlohmann::json& calibration);

    std::string path_for(const std::string& stable_id) const;
    const std::string& dir() const { return dir_; }

private:
    std::optional<std::string> read_file(const std::string& stable_id, std::string* problem);
    bool is_protected(const std::string& stable_id) const;
    nlohmann::json read_doc(const std::string& stable_id);
    nlohmann::json cached_calibration(const std::string& stable_id);
    void write_doc(const std::string& stable_id, const nlohmann::json& doc);

    std::string dir_;
    mutable std::mutex mu_;            // load and save run on several threads
    std::set<std::string> protected_;  // ids whose file we could not read: never overwritten
    std::map<std::string, nlohmann::json> calibration_;  // what save() writes back, per id
    std::mutex write_mu_;  // one writer at a time: the temp file's name is per id, and a
                           // calibration stored meanwhile must not be written over by save()
};

}  // namespace imud
