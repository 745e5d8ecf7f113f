#include "devices/iio/iio_merge.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace imud::iio {

Merger::Merger(const std::vector<std::uint8_t>& fields, std::int64_t hold_ns)
    : hold_ns_(hold_ns), recent_(fields.size()), offset_(fields.size(), 0) {
    bool found = false;
    for (std::uint8_t want : {std::uint8_t{kHasGyr}, std::uint8_t{kHasAcc}}) {
        for (std::size_t i = 0; i < fields.size() && !found; ++i)
            if (fields[i] & want) {
                lead_ = i;
                found = true;
            }
    }
}

void Merger::push(std::size_t i, const Reading& r, std::vector<Sample>& out) {
    if (i >= recent_.size()) return;
    if (i != lead_) {
        if (r.valid & (kHasAcc | kHasGyr)) {
            recent_[i].push_back(r);
            if (recent_[i].size() > 32) recent_[i].pop_front();
        }
        if (r.valid & kHasMag) mags_.push_back(r);
        if (mags_.size() > 64) {  // no lead readings for a long while: keep it bounded
            mags_.pop_front();
            ++mag_dropped_;
        }
        return;
    }
    Sample s;
    s.t_ns = r.t_ns;
    s.valid = r.valid;
    s.acc = r.acc;
    s.gyr = r.gyr;
    s.mag = r.mag;
    s.temp_c = (r.valid & kHasTemp) ? r.temp_c : std::nan("");
    if (recent_.size() == 1) {  // one device: nothing else can belong to this Sample
        out.push_back(s);
        return;
    }
    // Hold this Sample until the next lead reading: the other devices' readings for the same
    // instant (and a magnetometer reading up to half a period later) may still be unread.
    if (pending_) release(s.t_ns, out);
    pending_sample_ = s;
    pending_ = true;
}

void Merger::pair_inertial(Sample& s) {
    for (std::size_t k = 0; k < recent_.size(); ++k) {
        if (k == lead_ || recent_[k].empty()) continue;
        // The reading nearest to where this stream's partner is expected: the lead time plus
        // the stream's usual offset (hid-sensor-hub stamps each report as it arrives, so the
        // accelerometer's stamp runs a fairly steady few ms ahead of or behind the gyro's).
        const std::int64_t target = s.t_ns + offset_[k];
        const Reading* best = nullptr;
        for (const Reading& x : recent_[k])
            if (!best || std::llabs(x.t_ns - target) < std::llabs(best->t_ns - target)) best = &x;
        const Reading& o = *best;
        if (std::llabs(o.t_ns - s.t_ns) > hold_ns_) continue;  // too far (or a stalled stream)
        offset_[k] += (o.t_ns - s.t_ns - offset_[k]) / 8;      // follows drift, damps jitter
        if ((o.valid & kHasAcc) && !(s.valid & kHasAcc)) {
            s.acc = o.acc;
            s.valid |= kHasAcc;
        }
        if ((o.valid & kHasGyr) && !(s.valid & kHasGyr)) {
            s.gyr = o.gyr;
            s.valid |= kHasGyr;
        }
        if ((o.valid & kHasTemp) && !(s.valid & kHasTemp)) {
            s.temp_c = o.temp_c;
            s.valid |= kHasTemp;
        }
    }
}

void Merger::release(std::int64_t next_t_ns, std::vector<Sample>& out) {
    pair_inertial(pending_sample_);
    const std::int64_t mid = pending_sample_.t_ns + (next_t_ns - pending_sample_.t_ns) / 2;
    bool have_mag = false;
    Reading m;
    while (!mags_.empty() && mags_.front().t_ns <= mid) {
        if (have_mag) ++mag_dropped_;  // two compass readings for one Sample: keep the later
        m = mags_.front();
        have_mag = true;
        mags_.pop_front();
    }
    if (have_mag && !(pending_sample_.valid & kHasMag)) {
        pending_sample_.mag = m.mag;
        pending_sample_.valid |= kHasMag;
    }
    out.push_back(pending_sample_);
    pending_ = false;
}

void Merger::flush(std::vector<Sample>& out) {
    // Nothing later will come: the compass readings held go to this last Sample.
    if (pending_) release(std::numeric_limits<std::int64_t>::max() / 2, out);
}

}  // namespace imud::iio
