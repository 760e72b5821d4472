// frame_writer.hpp: numbered PNG files written by a thread of their own.
//
// push() queues a frame (blocking while the bounded queue is full) and returns at once;
// the writer thread encodes frame_000000.png, frame_000001.png, ... with write_png (each
// file atomic). the first write error is kept, with the path, and later frames are
// dropped; nothing throws across the thread. finish() (or the destructor) writes what is
// queued and joins the thread.
#pragma once

#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "hapto/core/image.hpp"

namespace hapto::render {

struct FrameWriterDef {
  std::string folder = ".";       // must exist; it is not created
  std::string prefix = "frame_";  // files are folder/prefix + 6-digit number + ".png"
  int first_index = 0;
  int queue_capacity = 4;  // frames waiting to be encoded, >= 1
};

class FrameWriter {
 public:
  explicit FrameWriter(const FrameWriterDef& def = {});  // throws std::invalid_argument
  ~FrameWriter();                                        // finish()
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // queues frame as the next numbered file; false (frame dropped) once a write has failed
  // or after finish()
  bool push(image::Image frame);
  void finish();  // writes everything queued, then stops the thread; idempotent

  std::optional<std::string> error() const;  // the first failure, naming the file
  int frames_written() const;
  std::string path_for(int index) const;  // folder/prefix000123.png

 private:
  void run();

  FrameWriterDef def_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;  // queue grew or shrank, or stopping
  std::deque<std::pair<int, image::Image>> queue_;
  int next_index_ = 0;
  int written_ = 0;
  bool stopping_ = false;
  std::optional<std::string> error_;
  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace hapto::render
