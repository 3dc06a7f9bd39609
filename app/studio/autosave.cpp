#include "autosave.hpp"

#include <cstdio>

namespace curvy::studio {

AutosaveWriter::AutosaveWriter(std::filesystem::path path) : path_(std::move(path)), thread_([this] { loop(); }) {}

AutosaveWriter::~AutosaveWriter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void AutosaveWriter::submit(Project p) {
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(p);
  }
  wake_.notify_all();
}

void AutosaveWriter::flush() {
  std::unique_lock lock(mutex_);
  idle_.wait(lock, [&] { return !pending_ && !writing_; });
}

void AutosaveWriter::remove() {
  flush();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

size_t AutosaveWriter::writes() const {
  std::lock_guard lock(mutex_);
  return writes_;
}

std::string AutosaveWriter::last_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void AutosaveWriter::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
    if (!pending_) break;  // stopping with nothing left to write
    Project p = std::move(*pending_);
    pending_.reset();
    writing_ = true;
    lock.unlock();
    std::string error;
    try {
      save_project(path_, p);  // atomic: a crash mid-write leaves the previous autosave
    } catch (const std::exception& e) {
      error = e.what();
      std::fprintf(stderr, "curvy-studio: autosave to %s failed: %s\n", path_.string().c_str(), e.what());
    }
    lock.lock();
    writing_ = false;
    error_ = error;
    if (error.empty()) ++writes_;
    if (!pending_) idle_.notify_all();
  }
  writing_ = false;
  idle_.notify_all();
}

}  // namespace curvy::studio
