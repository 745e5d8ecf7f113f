// Register-level model of the TDK InvenSense ICM-42688-P (DS-000347; the ICM-42605 with
// who_am_i = 0x42): five user banks behind REG_BANK_SEL, reset values of the register map,
// soft reset, sensor modes, rates and full scales, the data registers and the FIFO.
//
// Modelled: REG_BANK_SEL (0x76 in every bank; banks 0, 1, 2, 3, 4 each their own file), reset
// values (bank 0: DRIVE_CONFIG 0x05, INTF_CONFIG0 0x30, INTF_CONFIG1 0x91, GYRO/ACCEL_CONFIG0
// 0x06, GYRO_CONFIG1 0x16, GYRO_ACCEL_CONFIG0 0x11, ACCEL_CONFIG1 0x0d, TMST_CONFIG 0x23,
// APEX_CONFIG0 0x82, FSYNC_CONFIG 0x10, INT_CONFIG1 0x10, INT_SOURCE0 0x10, WHO_AM_I 0x47,
// data registers -32768; bank 1: GYRO_CONFIG_STATIC2..5 0xa0 0x0d 0xaa 0x80, INTF_CONFIG4 0x83,
// INTF_CONFIG6 0x5f; bank 2: ACCEL_CONFIG_STATIC2..4 0x30 0x40 0x62; factory self-test codes
// settable), DEVICE_CONFIG SOFT_RESET (every bank back to reset, bank 0, INT_STATUS
// RESET_DONE), PWR_MGMT0 gyro / accel off-standby-LN and TEMP_DIS, GYRO/ACCEL ODR and FS codes,
// SENSOR_DATA_ENDIAN, INT_STATUS (RESET_DONE, DATA_RDY, FIFO_THS, FIFO_FULL; cleared on read),
// the FIFO (2048 bytes) in bypass, stream (full: the oldest packet gives way) and stop-on-full
// (full: the new packet is lost) mode, packets 1 (accel), 2 (gyro) and 3 (both, 16 bytes) with
// the header bits ACCEL, GYRO, TMST (10 with TMST_EN), ODR_ACCEL/ODR_GYRO on the first packet
// after a rate change, the 8-bit FIFO temperature, the 16-bit timestamp (1 or 16 µs, absolute or
// delta), FIFO_COUNTH:L in bytes or records, big- or little-endian, latched by reading COUNTH,
// FIFO_DATA popping without address increment (0xff when empty), FIFO_LOST_PKT0/1, the
// watermark (FIFO_THS), SIGNAL_PATH_RESET FIFO_FLUSH, and a start-up time during which a
// sensor just turned on outputs -32768.
// Self-test: an axis enabled in SELF_TEST_CONFIG (the accelerometer's with ACCEL_ST_POWER) moves by
// its factory response, 2620 / 2^(3 − FS) · 1.01^(ST code − 1) LSB (× self_test_scale).
// Not modelled: packet 4 (20-bit), APEX, FSYNC, the AAF and UI filters (outputs are the input
// quantised), user offsets, low-power mode timing, INT pins.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "devices/sample.hpp"
#include "tests/chip_models/register_model.hpp"

namespace imud::models {

class Icm42688Model final : public RegisterModel {
public:
    Icm42688Model() { reset(); }

    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;
    std::uint8_t next_register(std::uint8_t reg) const override;

    /// Power-on / SOFT_RESET state.
    void reset();
    /// Runs the chip for dt_s seconds: one sample per ODR period, gyro [rad/s], acceleration
    /// [m/s²] in the chip frame, temperature [°C].
    void advance(double dt_s, const Vec3d& gyr_rad_s, const Vec3d& acc_m_s2, double temp_c);

    /// A register of a bank as stored, without read side effects.
    std::uint8_t peek(std::uint8_t bank, std::uint8_t reg) const {
        return banks_[bank][reg & 0x7f];
    }
    std::size_t fifo_bytes() const { return fifo_.size(); }
    double odr_hz() const;
    /// One LSB at the configured scale: [rad/s] and [m/s²].
    double gyro_lsb() const;
    double accel_lsb() const;

    std::uint8_t who_am_i = 0x47;
    /// Factory self-test codes (bank 1 XG/YG/ZG_ST_DATA, bank 2 XA/YA/ZA_ST_DATA), kept by reset.
    std::array<std::uint8_t, 3> gyro_st_code{0x98, 0xa1, 0x9c};
    std::array<std::uint8_t, 3> accel_st_code{0x8e, 0x92, 0x95};
    /// The self-test response as a fraction of the factory one (1: a healthy chip).
    double self_test_scale = 1.0;
    double gyro_startup_s = 0;   ///< outputs -32768 for this long after the gyro is turned on
    double accel_startup_s = 0;  ///< the same for the accelerometer
    std::uint64_t samples_produced = 0;
    std::uint64_t packets_lost = 0;

private:
    std::uint8_t& reg0(std::uint8_t r) { return banks_[0][r]; }
    std::uint8_t reg0(std::uint8_t r) const { return banks_[0][r]; }
    bool big_endian() const;
    void put16(std::uint8_t* p, std::int16_t v) const;
    void push_packet(const std::vector<std::uint8_t>& pkt);
    std::uint16_t fifo_count() const;
    void sample(const Vec3d& gyr, const Vec3d& acc, double temp_c);
    double self_test_shift(std::size_t axis, bool gyro) const;  // [rad/s] or [m/s²]

    std::array<std::array<std::uint8_t, 128>, 5> banks_{};
    std::deque<std::uint8_t> fifo_;
    std::deque<std::size_t> packet_sizes_;
    std::uint8_t count_latch_ = 0;  // COUNTL as latched by the last COUNTH read
    bool count_latched_ = false;
    std::uint16_t lost_ = 0;
    double phase_s_ = 0;
    double time_us_ = 0;      // the chip's timestamp counter
    double last_odr_us_ = 0;  // for TMST_DELTA_EN
    double gyro_on_s_ = -1;   // time since the gyro was turned on (-1: off)
    double accel_on_s_ = -1;
    std::uint8_t last_gyro_odr_ = 0, last_accel_odr_ = 0;  // for the header ODR bits
    bool odr_changed_g_ = false, odr_changed_a_ = false;
};

/// The model as a passive register file (i2c-stub) can show it: one flat file, so REG_BANK_SEL
/// means nothing there. This view ignores writes of REG_BANK_SEL and reaches bank 0 always; the
/// driver's bank-1/2 writes land on bank 0's reserved addresses. Players mirror through it: a
/// copy of several writes at once can otherwise hand the model a bank switch out of order.
class Icm42688Bank0View final : public RegisterModel {
public:
    explicit Icm42688Bank0View(Icm42688Model& m) : m_(m) {}
    std::uint8_t read(std::uint8_t reg) override;
    void write(std::uint8_t reg, std::uint8_t value) override;

private:
    Icm42688Model& m_;
};

/// One LSB of the gyro FS_SEL code [rad/s] and the accel FS_SEL code [m/s²].
double icm42688_gyro_lsb(std::uint8_t fs_code);
double icm42688_accel_lsb(std::uint8_t fs_code);

}  // namespace imud::models
