#include "hapto/core/png_file.hpp"

#include <string>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <png.h>
#include <unistd.h>

namespace hapto::image {
namespace {

// shared with the libpng callbacks; plain data so that longjmp may cross it.
struct WriteState {
  std::FILE* file = nullptr;
  int write_errno = 0;  // errno of a failed fwrite/fflush, 0 if none
  char message[256] = {};
};

void on_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<WriteState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof st->message, "libpng: %s", msg);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}  // warnings are not fatal

void on_write(png_structp png, png_bytep data, std::size_t n) {
  auto* st = static_cast<WriteState*>(png_get_io_ptr(png));
  if (std::fwrite(data, 1, n, st->file) != n) {
    st->write_errno = errno;
    png_error(png, "write failed");
  }
}

void on_flush(png_structp png) {
  auto* st = static_cast<WriteState*>(png_get_io_ptr(png));
  if (std::fflush(st->file) != 0) {
    st->write_errno = errno;
    png_error(png, "flush failed");
  }
}

// everything libpng may longjmp out of; no locals with destructors here.
void write_body(png_structp png, png_infop info, WriteState* st, const Image& img) {
  png_set_write_fn(png, st, on_write, on_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height),
               8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(img.width) * 3;
  for (int y = 0; y < img.height; ++y) png_write_row(png, img.rgb.data() + y * stride);
  png_write_end(png, nullptr);
}

// encodes img into st->file; false (with st->message set) on any libpng error.
bool encode(WriteState* st, const Image& img) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, st, on_error, on_warning);
  if (png == nullptr) {
    std::snprintf(st->message, sizeof st->message, "libpng: cannot create write struct");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(st->message, sizeof st->message, "libpng: cannot create info struct");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  write_body(png, info, st, img);
  png_destroy_write_struct(&png, &info);
  return true;
}

// "what: strerror(err)"; callers copy errno first, as building `what` may change it.
std::string os_error(const std::string& what, int err) { return what + ": " + std::strerror(err); }

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw std::runtime_error("cannot write PNG '" + path + "': " + reason);
}

}  // namespace

void write_png(const std::string& path, const Image& img) {
  if (img.width <= 0 || img.height <= 0 ||
      img.rgb.size() != static_cast<std::size_t>(img.width) * img.height * 3) {
    throw std::invalid_argument("write_png: image size does not match its " +
                                std::to_string(img.width) + "x" + std::to_string(img.height) +
                                " dimensions ('" + path + "')");
  }
  const std::string tmp = path + ".tmp";
  WriteState st;
  st.file = std::fopen(tmp.c_str(), "wb");
  if (st.file == nullptr) {
    const int err = errno;
    fail(path, os_error("cannot create '" + tmp + "'", err));
  }

  // encode, then make the bytes durable before the rename publishes them (fsync gives
  // EINVAL for special files that cannot be synced; that is not an error here)
  std::string reason;
  int err = 0;
  if (!encode(&st, img)) {
    reason = st.write_errno != 0 ? os_error("cannot write '" + tmp + "'", st.write_errno)
                                 : std::string(st.message);
  } else if (std::fflush(st.file) != 0 || (::fsync(::fileno(st.file)) != 0 && errno != EINVAL)) {
    err = errno;
    reason = os_error("cannot flush '" + tmp + "'", err);
  }
  if (std::fclose(st.file) != 0 && reason.empty()) {
    err = errno;
    reason = os_error("cannot close '" + tmp + "'", err);
  }
  if (reason.empty() && std::rename(tmp.c_str(), path.c_str()) != 0) {
    err = errno;
    reason = os_error("cannot rename '" + tmp + "'", err);
  }
  if (!reason.empty()) {
    std::remove(tmp.c_str());  // only reached once we created tmp ourselves
    fail(path, reason);
  }
}

Rgb Image::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height) {
    throw std::out_of_range("Image::at: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside " + std::to_string(width) + "x" + std::to_string(height));
  }
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                         static_cast<std::size_t>(x)) *
                        3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

}  // namespace hapto::image
