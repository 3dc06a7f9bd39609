#pragma once
// Autosave off the UI thread: the UI takes a
// snapshot of the project (Document::project_snapshot, a copy of Q, the settings
// and a refined mesh) and hands it over; a worker thread writes it atomically
// (curvy::save_project via core/atomic_file.hpp), so a frame never waits for the
// disk. A newer snapshot replaces one not yet written; only the latest counts.
#include <condition_variable>
#include <cstddef>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "curvy/quality/quality_io.hpp"

namespace curvy::studio {

class AutosaveWriter {
 public:
  explicit AutosaveWriter(std::filesystem::path path);
  /// Writes what is pending, then stops.
  ~AutosaveWriter();
  AutosaveWriter(const AutosaveWriter&) = delete;
  AutosaveWriter& operator=(const AutosaveWriter&) = delete;

  const std::filesystem::path& path() const { return path_; }
  /// Queues `p` for writing (replacing a queued one); returns at once.
  void submit(Project p);
  /// Waits until nothing is queued or being written.
  void flush();
  /// flush(), then deletes the file (a clean exit, or the user discarded it).
  void remove();
  /// Snapshots written so far.
  size_t writes() const;
  /// The last failed write's message ("" if none failed since the last success).
  std::string last_error() const;

 private:
  void loop();
  std::filesystem::path path_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::optional<Project> pending_;
  bool writing_ = false, stop_ = false;
  size_t writes_ = 0;
  std::string error_;
  std::thread thread_;  // last: starts after the members above exist
};

}  // namespace curvy::studio
