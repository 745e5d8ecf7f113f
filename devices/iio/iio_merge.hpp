// Merging the readings of the iio:devices of one IMU into Samples.
// One device with accel and anglvel: each reading is one Sample. Several devices (hid-sensor-hub:
// accel_3d, gyro_3d, magn_3d each with its own buffer and timestamps): the lead stream (the one
// with a gyro, else the accelerometer) makes one Sample per reading, held until the next lead
// reading so that the other streams' readings of the same instant have been read too. The
// other inertial stream's reading nearest to the lead time plus that stream's learned offset
// (of its last 32, and within `hold_ns`) fills its fields and sets their valid bit (a reading
// may serve two Samples when the lead runs faster); a magnetometer reading is attached once,
// with kHasMag, to the lead Sample nearest in time.
// Pure: no clock, no I/O.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "devices/iio/iio_channels.hpp"
#include "devices/sample.hpp"

namespace imud::iio {

class Merger {
public:
    /// `fields[i]`: the SampleField bits stream i (one iio:device) delivers. The lead is the
    /// first stream with a gyro, else the first with an accelerometer, else stream 0.
    /// `hold_ns`: how far apart a non-lead inertial reading and a lead one may be and still
    /// share a Sample [ns].
    Merger(const std::vector<std::uint8_t>& fields, std::int64_t hold_ns);

    std::size_t lead() const { return lead_; }

    /// Feeds one reading of stream `i`, its t_ns already on CLOCK_MONOTONIC. Samples complete
    /// by it are appended to `out` (device, seq left for the caller). Call non-lead streams
    /// before the lead one for readings taken in the same poll round.
    void push(std::size_t i, const Reading& r, std::vector<Sample>& out);

    /// Emits what is still held (the last lead Sample, waiting for its partners).
    void flush(std::vector<Sample>& out);

    std::uint64_t mag_dropped() const { return mag_dropped_; }

private:
    void pair_inertial(Sample& s);
    void release(std::int64_t next_t_ns, std::vector<Sample>& out);

    std::size_t lead_ = 0;
    std::int64_t hold_ns_;
    std::vector<std::deque<Reading>> recent_;  // per non-lead stream, its last readings
    std::vector<std::int64_t> offset_;         // per non-lead stream: its t minus the lead's
    std::deque<Reading> mags_;                 // magnetometer readings not yet attached
    bool pending_ = false;  // a lead Sample held back one reading for its partners
    Sample pending_sample_;
    std::uint64_t mag_dropped_ = 0;
};

}  // namespace imud::iio
