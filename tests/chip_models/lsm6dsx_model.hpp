// Register-level model of the ST LSM6DSO / LSM6DSOX (who_am_i 0x6c) and ISM330DHCX (0x6b):
// datasheets DS12140, DS13083, DS13012.
//
// Modelled: reset values (PIN_CTRL 0x3f, CTRL3_C 0x04, CTRL9_XL 0xe0, the rest of the user page
// 0), FUNC_CFG_ACCESS selecting the embedded-function page (bit 7) or the sensor-hub page (bit 6)
// (each its own register file; WHO_AM_I is only in the user page), CTRL3_C SW_RESET (user page
// back to reset, the bit self-clears) and BOOT (self-clears), auto-increment only with IF_INC,
// ODR_XL / ODR_G and FS (FS_125, and FS_4000 on the ISM330DHCX), STATUS_REG XLDA/GDA/TDA
// cleared by reading the outputs, OUT_TEMP (256 LSB/°C, 0 at 25 °C), and the FIFO: 512 words
// of TAG + 6 bytes, batched at BDR_XL / BDR_GY (capped at each sensor's ODR) and ODR_T_BATCH for
// the temperature, tags 0x01 gyro, 0x02 accel, 0x03 temperature with TAG_CNT (the 2-bit time
// slot) and TAG_PARITY (the tag byte has even parity), in bypass (empties it), FIFO (stops when
// full) and continuous mode (the oldest word gives way); FIFO_STATUS1/2 DIFF_FIFO, WTM_IA
// (WTM[8:0]), FIFO_OVR_IA, FIFO_FULL_IA, FIFO_OVR_LATCHED (cleared by reading FIFO_STATUS2);
// reading FIFO_DATA_OUT_Z_H (0x7e) pops the word and the address wraps to the tag (0x78).
// Within a time slot the gyro word is written before the accelerometer word. Self-test:
// CTRL5_C ST_XL (01 positive, 10 negative) and ST_G (01 positive, 11 negative) add st_accel_mg /
// st_gyro_dps (public, so a test can make it fail) to every axis.
// The sensor hub (lsm6dsx_model_shub.cpp): slaves (AuxChipModels, e.g. st_mag_models) attached
// to the aux bus at their addresses; with MASTER_ON, one cycle per accelerometer sample at
// min(SHUB_ODR, ODR_XL): SLV0..SLV(AUX_SENS_ON) reads of NUMOP bytes (the slave's own address
// increment) into SENSOR_HUB_1.. one after another, batched as tag 0x0e + n words (after the
// accelerometer word of the slot) with BATCH_EXT_SENS_n_EN; SLV0 writes of DATAWRITE_SLV0, every
// cycle or once with WRITE_ONCE (WR_ONCE_DONE); SLAVEn_NACK when nothing is attached at the
// address (a batched slave then writes a tag 0x19 word); SENS_HUB_ENDOP at the end of a cycle;
// STATUS_MASTER mirrored at STATUS_MASTER_MAINPAGE; RST_MASTER_REGS clears the master registers.
// Not modelled: compressed words, timestamp and CFG-change words (DEC_TS_BATCH, ODRCHG_EN),
// the trigger modes (continuous-to-FIFO etc. behave as continuous), interrupts, filters,
// the hub's pass-through, START_CONFIG (external trigger) and pull-ups, embedded
// functions.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <vector>

#include "devices/sample.hpp"
#include "tests/chip_models/invensense_model_util.hpp"
#include "tests/chip_models/register_model.hpp"

namespace imud::models {

class Lsm6dsxModel final : public RegisterModel {
public:
    explicit Lsm6dsxModel(std::uint8_t who = 0x6c) : who_am_i(who) { reset(); }

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    std::uint8_t next_register(std::uint8_t reg) const override;

    void reset();
    /// Runs the sensors for dt_s seconds: gyro [rad/s], acceleration [m/s²], temperature [°C].
    void advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2, double temp_c);

    std::uint8_t peek(std::uint8_t reg) const { return user_[reg & 0x7f]; }
    std::uint8_t peek_shub(std::uint8_t reg) const { return shub_[reg & 0x7f]; }
    /// Wires `chip` to the sensor hub's aux bus (SDx/SCx) at the 7-bit `address` (not owned);
    /// nullptr takes it off again.
    void attach_aux(std::uint8_t address, AuxChipModel* chip) {
        if (chip)
            aux_[address & 0x7f] = chip;
        else
            aux_.erase(address & 0x7f);
    }
    /// The field the aux chips measure as advance() runs [µT, their own axes].
    Vec3d aux_field_ut{};
    std::uint64_t shub_cycles = 0;
    /// The self-test force's output change per axis (CTRL5_C ST_XL / ST_G, positive; the
    /// negative modes give the opposite), added to what the sensor measures.
    double st_accel_mg = 400;
    double st_gyro_dps = 300;
    std::size_t fifo_words() const { return fifo_.size(); }
    double gyro_lsb() const;   ///< [rad/s]
    double accel_lsb() const;  ///< [m/s²]

    std::uint8_t who_am_i;
    std::uint64_t words_lost = 0;
    std::uint64_t slots = 0;  ///< time slots in which something was batched

private:
    using Word = std::array<std::uint8_t, 7>;
    std::array<std::uint8_t, 128>& page();
    double rate() const;
    void push(std::uint8_t tag, const std::array<std::int16_t, 3>& v);
    void push_word(Word w);
    void sample(const Vec3d& gyr, const Vec3d& acc, double temp_c);
    void shub_write(std::uint8_t reg, std::uint8_t value);
    /// One master cycle; returns the words it batches (tag byte without TAG_CNT / parity).
    std::vector<Word> shub_cycle();
    AuxChipModel* aux_at(std::uint8_t address) const;

    std::array<std::uint8_t, 128> user_{}, embedded_{}, shub_{};
    std::deque<Word> fifo_;
    Word out_{};  // the word shown at 0x78..0x7e
    bool out_valid_ = false;
    bool ovr_ = false, ovr_latched_ = false;
    double phase_s_ = 0;
    double g_phase_ = 0, a_phase_ = 0, t_phase_ = 0;  // batch accumulators [s]
    std::uint8_t tag_cnt_ = 0;
    std::map<std::uint8_t, AuxChipModel*> aux_;
    double shub_phase_ = 0;
    bool wr_once_done_ = false;
};

}  // namespace imud::models
