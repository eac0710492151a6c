#include "io/gif_writer.hpp"

#include "io/atomic_file.hpp"

#include <gif_lib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace anthesis::io {

namespace {

// Maps each pixel to the palette with Floyd–Steinberg error diffusion, so gradients that
// fall between palette colours dither instead of banding. Nearest colours are looked up
// through a cache on 5-bit channels.
void dither_to_palette(const Image& image, GifColorType* palette, int colours,
                       std::vector<GifByteType>& indices) {
    const int w = image.width, h = image.height;
    // The frame's commonest colour (the background, as a rule) goes into the palette
    // exactly, so flat areas stay flat instead of dithering around a near miss.
    {
        std::unordered_map<std::uint32_t, int> counts;
        std::uint32_t common = 0;
        int most = 0;
        for (std::size_t k = 0; k + 3 < image.rgba.size(); k += 16) {  // every 4th pixel
            const std::uint32_t c = (static_cast<std::uint32_t>(image.rgba[k]) << 16) |
                                    (static_cast<std::uint32_t>(image.rgba[k + 1]) << 8) |
                                    image.rgba[k + 2];
            if (++counts[c] > most) {
                most = counts[c];
                common = c;
            }
        }
        const int r = static_cast<int>(common >> 16), g = static_cast<int>((common >> 8) & 255),
                  b = static_cast<int>(common & 255);
        int best = 0;
        long best_d = 1L << 40;
        for (int k = 0; k < colours; ++k) {
            const long dr = r - palette[k].Red, dg = g - palette[k].Green, db = b - palette[k].Blue;
            if (dr * dr + dg * dg + db * db < best_d) {
                best_d = dr * dr + dg * dg + db * db;
                best = k;
            }
        }
        palette[best].Red = static_cast<GifByteType>(r);
        palette[best].Green = static_cast<GifByteType>(g);
        palette[best].Blue = static_cast<GifByteType>(b);
    }
    std::vector<int> cache(32 * 32 * 32, -1);
    auto nearest = [&](int r, int g, int b) {
        const int key = ((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3);
        if (cache[static_cast<std::size_t>(key)] < 0) {
            int best = 0;
            long best_d = 1L << 40;
            for (int k = 0; k < colours; ++k) {
                const long dr = r - palette[k].Red, dg = g - palette[k].Green,
                           db = b - palette[k].Blue;
                const long d = 2 * dr * dr + 4 * dg * dg + 3 * db * db;  // eyes weigh green most
                if (d < best_d) {
                    best_d = d;
                    best = k;
                }
            }
            cache[static_cast<std::size_t>(key)] = best;
        }
        return cache[static_cast<std::size_t>(key)];
    };
    // Error rows for this line and the next, 3 channels, one pixel of padding each side.
    std::vector<float> err_this(static_cast<std::size_t>(w + 2) * 3, 0.0f);
    std::vector<float> err_next(err_this.size(), 0.0f);
    for (int y = 0; y < h; ++y) {
        std::fill(err_next.begin(), err_next.end(), 0.0f);
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* px = image.pixel(x, y);
            int c[3];
            for (int k = 0; k < 3; ++k) {
                const float v = px[k] + err_this[static_cast<std::size_t>(x + 1) * 3 + k];
                c[k] = std::clamp(static_cast<int>(std::lround(v)), 0, 255);
            }
            const int index = nearest(c[0], c[1], c[2]);
            indices[static_cast<std::size_t>(y) * w + x] = static_cast<GifByteType>(index);
            const int chosen[3] = {palette[index].Red, palette[index].Green, palette[index].Blue};
            for (int k = 0; k < 3; ++k) {
                const float e = static_cast<float>(c[k] - chosen[k]);
                err_this[static_cast<std::size_t>(x + 2) * 3 + k] += e * 7.0f / 16.0f;
                err_next[static_cast<std::size_t>(x) * 3 + k] += e * 3.0f / 16.0f;
                err_next[static_cast<std::size_t>(x + 1) * 3 + k] += e * 5.0f / 16.0f;
                err_next[static_cast<std::size_t>(x + 2) * 3 + k] += e * 1.0f / 16.0f;
            }
        }
        std::swap(err_this, err_next);
    }
}

}  // namespace

struct GifWriter::Impl {
    std::string path;
    std::unique_ptr<AtomicFile> file;  // the temporary file giflib's bytes stream into
    std::string write_error;           // why the last write failed, when one did
    GifFileType* gif = nullptr;
    int width = 0, height = 0, delay = 5, count = 0;

    // Not finished (a failure, a cancel, a constructor that threw): the GIF is closed and
    // the temporary file removed, leaving nothing behind.
    ~Impl() {
        if (gif != nullptr) {
            int error = 0;
            EGifCloseFile(gif, &error);
        }
        file.reset();
    }

    // giflib's output function: C code that cannot be unwound through, so a failed write
    // is kept and reported as a short write (giflib then fails with E_GIF_ERR_WRITE_FAILED).
    // giflib does not check every write it makes (a code flushed mid-line), so it may write
    // again after one failed: the first failure is the one reported, and nothing more is
    // written.
    static int output(GifFileType* gif, const GifByteType* data, int size) {
        Impl& self = *static_cast<Impl*>(gif->UserData);
        if (!self.write_error.empty()) {
            return 0;
        }
        try {
            self.file->write(std::string_view(reinterpret_cast<const char*>(data),
                                              static_cast<std::size_t>(size)));
            return size;
        } catch (const IoError& e) {
            self.write_error = e.what();
            return 0;
        }
    }

    [[noreturn]] void fail(const std::string& what, int code) {
        if (!write_error.empty()) {  // "<path>: cannot write: No space left on device"
            throw IoError(write_error);
        }
        throw IoError(path + ": cannot write GIF: " + what + " (" + GifErrorString(code) + ")");
    }
};

int GifWriter::delay_hundredths(double frame_seconds) {
    return std::clamp(static_cast<int>(std::lround(frame_seconds * 100.0)), 2, 65535);
}

GifWriter::GifWriter(const std::string& path, int width, int height, double frame_seconds,
                     bool loop)
    : impl_(std::make_unique<Impl>()) {
    impl_->path = path;
    impl_->width = width;
    impl_->height = height;
    impl_->delay = delay_hundredths(frame_seconds);
    impl_->file = std::make_unique<AtomicFile>(path);  // throws "<path>: cannot write: <why>"
    int error = 0;
    impl_->gif = EGifOpen(impl_.get(), &Impl::output, &error);
    if (impl_->gif == nullptr) {
        throw IoError(path + ": cannot write: " + GifErrorString(error));
    }
    EGifSetGifVersion(impl_->gif, true);
    if (EGifPutScreenDesc(impl_->gif, width, height, 8, 0, nullptr) == GIF_ERROR) {
        impl_->fail("screen", impl_->gif->Error);
    }
    if (loop) {  // the NETSCAPE2.0 extension: repeat forever
        const unsigned char app[] = "NETSCAPE2.0";
        const unsigned char repeat[] = {1, 0, 0};
        if (EGifPutExtensionLeader(impl_->gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
            EGifPutExtensionBlock(impl_->gif, 11, app) == GIF_ERROR ||
            EGifPutExtensionBlock(impl_->gif, 3, repeat) == GIF_ERROR ||
            EGifPutExtensionTrailer(impl_->gif) == GIF_ERROR) {
            impl_->fail("loop extension", impl_->gif->Error);
        }
    }
}

GifWriter::~GifWriter() = default;

int GifWriter::frames() const {
    return impl_->count;
}

void GifWriter::add(const Image& image) {
    if (impl_->gif == nullptr) {
        throw IoError(impl_->path + ": the GIF is already finished");
    }
    if (image.width != impl_->width || image.height != impl_->height) {
        throw IoError(impl_->path + ": frame of " + std::to_string(image.width) + "x" +
                      std::to_string(image.height) + " in a " + std::to_string(impl_->width) + "x" +
                      std::to_string(impl_->height) + " GIF");
    }
    const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
    std::vector<GifByteType> r(n), g(n), b(n), indices(n);
    for (std::size_t k = 0; k < n; ++k) {
        r[k] = image.rgba[k * 4];
        g[k] = image.rgba[k * 4 + 1];
        b[k] = image.rgba[k * 4 + 2];
    }
    int colours = 256;
    ColorMapObject* map = GifMakeMapObject(256, nullptr);
    if (map == nullptr ||
        GifQuantizeBuffer(static_cast<unsigned>(image.width), static_cast<unsigned>(image.height),
                          &colours, r.data(), g.data(), b.data(), indices.data(),
                          map->Colors) == GIF_ERROR) {
        GifFreeMapObject(map);
        throw IoError(impl_->path + ": cannot quantise frame " + std::to_string(impl_->count));
    }
    dither_to_palette(image, map->Colors, colours, indices);
    GraphicsControlBlock gcb{};
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = impl_->delay;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType extension[4];
    const std::size_t length = EGifGCBToExtension(&gcb, extension);
    const bool ok =
        EGifPutExtension(impl_->gif, GRAPHICS_EXT_FUNC_CODE, static_cast<int>(length), extension) !=
            GIF_ERROR &&
        EGifPutImageDesc(impl_->gif, 0, 0, image.width, image.height, false, map) != GIF_ERROR;
    GifFreeMapObject(map);
    if (!ok) {
        impl_->fail("frame " + std::to_string(impl_->count), impl_->gif->Error);
    }
    for (int y = 0; y < image.height; ++y) {
        if (EGifPutLine(impl_->gif, indices.data() + static_cast<std::size_t>(y) * image.width,
                        image.width) == GIF_ERROR) {
            impl_->fail("frame " + std::to_string(impl_->count), impl_->gif->Error);
        }
    }
    ++impl_->count;
}

void GifWriter::finish() {
    if (impl_->gif == nullptr) {
        return;
    }
    int error = 0;
    GifFileType* gif = impl_->gif;
    impl_->gif = nullptr;
    if (EGifCloseFile(gif, &error) == GIF_ERROR) {
        impl_->file.reset();
        impl_->fail("trailer", error);
    }
    impl_->file->commit();  // throws "<path>: cannot write: <why>", leaving nothing
    impl_->file.reset();
}

}  // namespace anthesis::io
