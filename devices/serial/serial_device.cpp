#include "devices/serial/serial_device.hpp"

#include <poll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "devices/serial/protocols.hpp"
#include "devices/serial/tty.hpp"

namespace imud {

SerialConfig SerialConfig::from_uri(const DeviceUri& uri) {
    SerialConfig c;
    if (uri.path.empty())
        throw uri.error("serial needs a device node: serial:/dev/ttyUSB0?protocol=...");
    c.path = uri.path;
    uri.require_known_keys({"protocol", "baud", "rate", "silent_after", "reconnect"},
                           {{"the protocol's own", serial::decoder_keys()}});
    c.protocol = uri.get("protocol", "");
    if (c.protocol.empty()) throw uri.error("protocol: missing (" + serial::protocol_names() + ")");
    const serial::Protocol& p = serial::protocol_of(c.protocol, uri);
    c.baud = static_cast<long>(uri.get_int("baud", p.default_baud, 1200, 4000000));
    if (!serial::baud_supported(c.baud))
        throw uri.error("baud: " + std::to_string(c.baud) + " is not a standard rate");
    c.rate_hz = uri.get_double("rate", 0, 0, 100000);
    c.liveness = reader::Liveness::from_uri(uri);
    return c;
}

SerialDevice::SerialDevice(SerialConfig cfg, const DeviceUri& uri)
    : cfg_(std::move(cfg)),
      decoder_(serial::make_decoder(cfg_.protocol, uri)),
      loop_(*this, cfg_.liveness) {
    info_.uri = uri.text;
    info_.driver = "serial";
    info_.path = cfg_.path;
    info_.model = decoder_->name();
    info_.rate_hz = cfg_.rate_hz;
    info_.has_mag = true;
    // The USB serial number survives replugging into another port; without one, the node and
    // the protocol are the best we know.
    const std::string usb = serial::usb_serial_of(cfg_.path);
    info_.stable_id = usb.empty() ? "serial-" + cfg_.path + "-" + cfg_.protocol
                                  : "usb-" + usb + "-" + cfg_.protocol;
}

SerialDevice::~SerialDevice() { stop(); }

void SerialDevice::start(const DeviceContext& ctx) {
    if (loop_.started()) throw DeviceError("serial: already started");
    fd_ = serial::open_tty(cfg_.path, cfg_.baud);  // a node missing at start is the caller's error
    loop_.start(ctx);
}

void SerialDevice::stop() { loop_.stop(); }

void SerialDevice::close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
}

DeviceStatus SerialDevice::status() const { return loop_.status(); }

std::map<std::string, std::uint64_t> SerialDevice::stats() const {
    std::lock_guard lock(mu_);
    return {{"bytes", bytes_.load()},
            {"samples", loop_.samples()},
            {"frames_ok", stats_copy_.frames_ok},
            {"frames_bad_checksum", stats_copy_.frames_bad_checksum},
            {"frames_bad_length", stats_copy_.frames_bad_length},
            {"garbage_bytes", stats_copy_.garbage_bytes},
            {"frames_ignored", stats_copy_.frames_ignored},
            {"frames_bad_value", stats_copy_.frames_bad_value},
            {"reconnects", loop_.reconnects()}};
}

reader::Reopen SerialDevice::reopen() {
    try {
        fd_ = serial::open_tty(cfg_.path, cfg_.baud);
    } catch (const DeviceError&) {
        return reader::Reopen::absent();  // still gone; the state already says so
    }
    decoder_->discard_partial();
    return reader::Reopen::opened();
}

std::int64_t SerialDevice::wait(std::int64_t, std::vector<int>& fds) {
    fds.push_back(fd_);
    return reader::kNever;
}

reader::ReadResult SerialDevice::read_once(std::span<const short> revents, std::int64_t now_ns,
                                           std::vector<Sample>& out) {
    if (revents[0] & POLLIN) {
        const ssize_t got = ::read(fd_, buf_.data(), buf_.size());
        const int err = errno;
        if (got > 0) {
            bytes_ += static_cast<std::uint64_t>(got);
            decoded_.clear();
            decoder_->feed(
                std::span<const std::uint8_t>(buf_.data(), static_cast<std::size_t>(got)),
                decoded_);
            stamp(decoded_, now_ns, out);
            {
                std::lock_guard lock(mu_);
                stats_copy_ = decoder_->stats();
            }
            return {!decoded_.empty(), false, {}};
        }
        if (got < 0 && (err == EAGAIN || err == EINTR)) return {};
        return {false, true, cfg_.path + ": " + (got == 0 ? "end of file" : std::strerror(err))};
    }
    if (revents[0] & (POLLHUP | POLLERR | POLLNVAL)) return {false, true, cfg_.path + ": hangup"};
    return {};
}

// Time stamps: with a device clock, device time + the smallest host−device offset seen (the
// least-delayed frame is closest to the truth). Without one, the samples of one read are spread
// back from the read time by the learned period, so a burst does not share one stamp.
void SerialDevice::stamp(std::vector<serial::DecodedSample>& decoded, std::int64_t read_ns,
                         std::vector<Sample>& out) {
    const auto n = static_cast<std::int64_t>(decoded.size());
    if (n == 0) return;
    const std::int64_t last_t = loop_.last_t_ns();
    if (!decoded.front().has_device_time && last_t > 0) {
        const double per = static_cast<double>(read_ns - last_t) / static_cast<double>(n);
        period_ns_ = period_ns_ == 0 ? per : 0.98 * period_ns_ + 0.02 * per;
    }
    for (std::int64_t i = 0; i < n; ++i) {
        serial::DecodedSample& d = decoded[static_cast<std::size_t>(i)];
        if (d.has_device_time) {
            const std::int64_t off = read_ns - d.device_time_ns;
            if (!have_offset_ || off < clock_offset_ns_) clock_offset_ns_ = off;
            have_offset_ = true;
            d.sample.t_ns = d.device_time_ns + clock_offset_ns_;
        } else {
            d.sample.t_ns =
                read_ns - static_cast<std::int64_t>(period_ns_ * static_cast<double>(n - 1 - i));
        }
        out.push_back(d.sample);  // the loop makes the stamps strictly increasing
    }
}

std::string serial_summary() {
    return "serial IMU: serial:/dev/ttyUSB0?protocol=" + serial::protocol_names("|") +
           "&baud=115200, or protocol=bno055[&mode=amg|ndof] (BNO055 UART, polled)";
}

std::unique_ptr<Device> make_serial_device(const DeviceUri& uri) {
    return std::make_unique<SerialDevice>(SerialConfig::from_uri(uri), uri);
}

}  // namespace imud
