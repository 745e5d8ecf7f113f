// The LSM6DSX model's sensor hub: master registers and one master cycle; see lsm6dsx_model.hpp.
#include <algorithm>

#include "devices/chips/st/lsm6dsx_regs.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"

namespace imud::models {

namespace sx = chips::lsm6dsx;

AuxChipModel* Lsm6dsxModel::aux_at(std::uint8_t address) const {
    const auto it = aux_.find(static_cast<std::uint8_t>(address & 0x7f));
    return it == aux_.end() ? nullptr : it->second;
}

void Lsm6dsxModel::shub_write(std::uint8_t reg, std::uint8_t value) {
    if (reg < sx::kMasterConfig || reg == sx::kStatusMaster) return;  // outputs: read-only
    if (reg == sx::kMasterConfig && (value & sx::kMcRstMasterRegs)) {
        std::fill(shub_.begin() + sx::kSensorHub1, shub_.begin() + sx::kStatusMaster + 1, 0);
        user_[sx::kStatusMasterMainpage] = 0;
        value &= static_cast<std::uint8_t>(~sx::kMcRstMasterRegs);
    }
    // A new transfer or a new master setting arms WRITE_ONCE again.
    if (reg >= sx::kMasterConfig && reg <= sx::kDatawriteSlv0) wr_once_done_ = false;
    shub_[reg] = value;
}

std::vector<Lsm6dsxModel::Word> Lsm6dsxModel::shub_cycle() {
    ++shub_cycles;
    const std::uint8_t mc = shub_[sx::kMasterConfig];
    const int slaves = (mc & sx::kMcAuxSensOnMask) + 1;
    std::vector<Word> words;
    std::uint8_t st = 0;
    std::size_t out = 0;  // next SENSOR_HUB_x byte
    for (int n = 0; n < slaves; ++n) {
        const std::size_t base = sx::kSlv0Add + 3 * static_cast<std::size_t>(n);
        const std::uint8_t add = shub_[base], sub = shub_[base + 1], cfg = shub_[base + 2];
        const auto nack = static_cast<std::uint8_t>(sx::kSmSlave0Nack << n);
        AuxChipModel* chip = aux_at(static_cast<std::uint8_t>(add >> 1));
        if (!(add & 1)) {  // a write: SLV0 only
            if (n != 0 || ((mc & sx::kMcWriteOnce) && wr_once_done_)) continue;
            if (!chip) {
                st |= nack;
                continue;
            }
            chip->write(sub, shub_[sx::kDatawriteSlv0]);
            if (mc & sx::kMcWriteOnce) wr_once_done_ = true;
            continue;
        }
        const std::size_t count = cfg & sx::kSlvNumopMask;
        if (count == 0) continue;
        const bool batch = cfg & sx::kSlvBatch;
        if (!chip) {
            st |= nack;
            if (batch) words.push_back(Word{sx::kTagShubNack});
            out += count;
            continue;
        }
        Word w{static_cast<std::uint8_t>(sx::kTagShubSlave0 + n)};
        std::uint8_t r = sub;
        for (std::size_t i = 0; i < count; ++i, ++out) {
            const std::uint8_t b = chip->read(r);
            r = chip->next_register(r);
            if (out < sx::kSensorHubRegs) shub_[sx::kSensorHub1 + out] = b;
            if (i < 6) w[1 + i] = b;
        }
        if (batch) words.push_back(w);
    }
    st |= sx::kSmEndop | (wr_once_done_ ? sx::kSmWrOnceDone : 0);
    shub_[sx::kStatusMaster] = st;
    user_[sx::kStatusMasterMainpage] = st;
    return words;
}

}  // namespace imud::models
