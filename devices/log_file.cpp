#include "devices/log_file.hpp"

#include <zlib.h>

#include <cerrno>
#include <fstream>
#include <system_error>

namespace imud {
namespace {

// A read-only streambuf over zlib's gzFile: 64 KiB at a time.
class GzReadBuf final : public std::streambuf {
public:
    explicit GzReadBuf(gzFile f) : f_(f) { setg(buf_, buf_, buf_); }
    ~GzReadBuf() override { gzclose(f_); }
    GzReadBuf(const GzReadBuf&) = delete;
    GzReadBuf& operator=(const GzReadBuf&) = delete;

protected:
    int_type underflow() override {
        if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
        const int n = gzread(f_, buf_, sizeof buf_);
        if (n <= 0) return traits_type::eof();  // end, or a damaged stream: stop there
        setg(buf_, buf_, buf_ + n);
        return traits_type::to_int_type(*gptr());
    }

private:
    gzFile f_;
    char buf_[1 << 16];
};

class GzInput final : public std::istream {
public:
    explicit GzInput(gzFile f) : std::istream(nullptr), buf_(f) { rdbuf(&buf_); }

private:
    GzReadBuf buf_;
};

}  // namespace

bool is_gzip_name(const std::string& path) { return path.ends_with(".gz"); }

std::unique_ptr<std::istream> open_log_file(const std::string& path) {
    errno = 0;
    if (is_gzip_name(path)) {
        gzFile f = gzopen(path.c_str(), "rb");
        if (f == nullptr)
            throw std::system_error(errno ? errno : ENOMEM, std::generic_category(), path);
        return std::make_unique<GzInput>(f);
    }
    auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*in) throw std::system_error(errno ? errno : EIO, std::generic_category(), path);
    return in;
}

}  // namespace imud
