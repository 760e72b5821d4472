// frame_writer.cpp: a bounded queue of frames drained by a PNG-encoding thread.
#include "hapto/render/frame_writer.hpp"

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <utility>

#include "hapto/core/png_file.hpp"

namespace hapto::render {

FrameWriter::FrameWriter(const FrameWriterDef& def) : def_(def), next_index_(def.first_index) {
  if (def.queue_capacity < 1 || def.first_index < 0 || def.folder.empty()) {
    throw std::invalid_argument(
        "FrameWriterDef: need a folder, queue_capacity >= 1, first_index >= 0");
  }
  thread_ = std::thread([this] { run(); });
}

FrameWriter::~FrameWriter() { finish(); }

std::string FrameWriter::path_for(int index) const {
  char number[32];
  std::snprintf(number, sizeof number, "%06d", index);
  return def_.folder + "/" + def_.prefix + number + ".png";
}

bool FrameWriter::push(image::Image frame) {
  std::unique_lock<std::mutex> lock(mutex_);
  // wait for room; give up on the frame once writing has failed or stopped
  changed_.wait(lock, [&] {
    return error_ || stopping_ || queue_.size() < static_cast<std::size_t>(def_.queue_capacity);
  });
  if (error_ || stopping_) return false;
  queue_.emplace_back(next_index_++, std::move(frame));
  changed_.notify_all();
  return true;
}

void FrameWriter::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::optional<std::string> FrameWriter::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

int FrameWriter::frames_written() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return written_;
}

void FrameWriter::run() {
  for (;;) {
    // the next frame, or the end once stopping with an empty queue
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
    if (queue_.empty()) return;
    auto [index, frame] = std::move(queue_.front());
    queue_.pop_front();
    const bool failed = error_.has_value();
    lock.unlock();
    changed_.notify_all();  // room for a waiting push
    if (failed) continue;   // drain, writing nothing more

    // encode outside the lock; keep the first failure (write_png names the path)
    std::string message;
    try {
      image::write_png(path_for(index), frame);
    } catch (const std::exception& e) {
      message = e.what();
    }
    lock.lock();
    if (message.empty())
      ++written_;
    else if (!error_)
      error_ = message;
    lock.unlock();
    changed_.notify_all();
  }
}

}  // namespace hapto::render
