// Animated GIF output with giflib: each frame gets its own 256-colour palette (giflib's
// median-cut GifQuantizeBuffer) and is mapped to it with Floyd–Steinberg dithering, so the
// petals' smooth gradients keep their colour instead of banding. The file is streamed to a
// temporary name (AtomicFile) and renamed only by finish(): a failure or a cancel leaves
// nothing.
#pragma once

#include "io/exporters.hpp"

#include <memory>
#include <string>

namespace anthesis::io {

class GifWriter {
  public:
    // `frame_seconds` becomes each frame's delay (in giflib's hundredths, at least 2).
    GifWriter(const std::string& path, int width, int height, double frame_seconds,
              bool loop = true);
    ~GifWriter();
    GifWriter(const GifWriter&) = delete;
    GifWriter& operator=(const GifWriter&) = delete;

    void add(const Image& image);
    // Closes the file and renames it into place; throws IoError.
    void finish();

    int frames() const;
    static int delay_hundredths(double frame_seconds);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace anthesis::io
