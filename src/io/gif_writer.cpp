#include "io/gif_writer.hpp"

#include "io/atomic_file.hpp"

#include <gif_lib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace anthesis::io {

struct GifWriter::Impl {
    std::string path;
    std::string temp;
    GifFileType* gif = nullptr;
    int width = 0, height = 0, delay = 5, count = 0;

    [[noreturn]] void fail(const std::string& what, int code) {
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
    impl_->temp = path + ".tmp-" + std::to_string(::getpid());
    impl_->width = width;
    impl_->height = height;
    impl_->delay = delay_hundredths(frame_seconds);
    int error = 0;
    impl_->gif = EGifOpenFileName(impl_->temp.c_str(), false, &error);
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

GifWriter::~GifWriter() {
    if (impl_->gif != nullptr) {
        int error = 0;
        EGifCloseFile(impl_->gif, &error);
        impl_->gif = nullptr;
        std::remove(impl_->temp.c_str());  // not finished: leave nothing behind
    }
}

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
        std::remove(impl_->temp.c_str());
        throw IoError(impl_->path + ": cannot write GIF: " + GifErrorString(error));
    }
    ::chmod(impl_->temp.c_str(), 0644);  // giflib creates files readable by the owner only
    if (std::rename(impl_->temp.c_str(), impl_->path.c_str()) != 0) {
        std::remove(impl_->temp.c_str());
        throw IoError(impl_->path + ": cannot write: cannot rename the finished file into place");
    }
}

}  // namespace anthesis::io
