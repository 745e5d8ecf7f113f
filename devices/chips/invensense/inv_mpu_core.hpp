// The MPU-6050 / MPU-6500 / MPU-9250 chip core (the kernel's inv_mpu_core.c + _ring.c + _magn.c
// in one driver): WHO_AM_I, reset, clock, ranges, DLPF, sample-rate divider, FIFO or data-register
// reads scaled to SI, and the magnetometer:
//   - MPU-9250/9255: the AK8963 in the package, through the I2C bypass when the bus can open aux
//     address 0x0c (I2C), else through the MPU's own I2C master (SPI): I2C_SLV0 copies ST1..ST2
//     into EXT_SENS_DATA each sample (and into the FIFO), decoded by Ak8963::decode().
//     The AK8963's axes differ from the MPU's (MPU-9250 product spec, orientation of axes figure: x
//     and y swapped, z inverted); mag is delivered in the MPU's accel/gyro frame: (y_ak, x_ak,
//     -z_ak).
//   - any chip with `mag=<name>` (GY-87: mpu6050 + qmc5883l / hmc5883l): a MagDriver from
//     mag_table() behind the I2C bypass, polled every ⌊odr/mag_odr⌋ samples; its field is passed on
//     in the magnetometer chip's own axes (the board decides how they sit).
// URI keys: fifo=0|1 (default 1), mag=none|ak8963|<mag_table name>, and the controls' initial
// values odr= accel_range= gyro_range= dlpf=.
// Units: acc m/s² (g = 9.80665), gyr rad/s, mag µT, temp °C. t_ns is left for the backend.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/ak8963.hpp"
#include "devices/chips/invensense/inv_aux_master.hpp"
#include "devices/chips/invensense/inv_common.hpp"
#include "devices/chips/invensense/inv_mpu_chips.hpp"

namespace imud::chips::inv {

class InvMpuCore final : public ChipDriver, private AuxMasterPort {
public:
    enum class MagPath { none, master, aux };

    /// `asked` is the `chip=` variant; probe() may find another (warns) or none (throws).
    /// Throws DeviceError for a bad option value.
    InvMpuCore(InvMpuVariant asked, ChipArgs args, InvTiming timing = default_timing());
    ~InvMpuCore() override;

    void probe() override;
    std::string model() const override { return hw_->name; }
    bool has_mag() const override { return mag_path_ != MagPath::none; }
    double odr_hz() const override;
    ChipReadResult read(std::vector<Sample>& out) override;

    std::vector<ControlInfo> controls() const override;
    ControlValue get_control(const std::string& name) const override;
    void set_control(const std::string& name, const ControlValue& value) override;
    std::map<std::string, std::uint64_t> stats() const override;
    /// MPU-6500 / MPU-9250: inv_selftest.hpp (inv_mpu_selftest.cpp); the MPU-6050 has none here.
    SelfTestResult self_test() override;
    std::vector<std::string> take_warnings() override {
        return std::exchange(pending_warnings_, {});
    }

    /// The "known but other WHO_AM_I" warning of the last probe, "" when none.
    const std::string& probe_warning() const { return warning_; }
    MagPath mag_path() const { return mag_path_; }
    /// Bytes per FIFO record (14, or 22 with the AK8963 block from I2C_SLV0).
    std::size_t record_size() const { return record_size_; }

private:
    struct Config {                   // what the controls set (kernel: inv_mpu6050_chip_config)
        std::uint8_t smplrt_div = 9;  // 1 kHz / (1 + 9) = 100 Hz
        std::size_t accel_fs = 1;     // ±4 g
        std::size_t gyro_fs = 2;      // ±1000 °/s
        std::size_t dlpf = 0;         // index into hw_->dlpf, set from hw_->dlpf_default
    };

    void apply_option(const std::string& key, const std::string& value);
    void reset();
    void write_config();
    void update_mag_every();
    void setup_mag();
    void setup_master_ak8963();
    void start_fifo();
    void reset_fifo();
    void write_user_ctrl(std::uint8_t extra = 0);
    bool st_read(std::array<std::int16_t, 6>& v);  // one self-test set, when DATA_RDY

    ChipReadResult read_fifo(std::vector<Sample>& out);
    ChipReadResult read_registers(std::vector<Sample>& out);
    /// Reads out.size() bytes from `reg` in bursts of at most max_burst; the FIFO stays on
    /// FIFO_R_W, other registers continue where the last burst stopped.
    void read_split(std::uint8_t reg, std::span<std::uint8_t> out, bool fifo);
    Sample decode_record(const std::uint8_t* rec);
    void poll_aux_mag(std::vector<Sample>& out, std::size_t first_new);

    // AuxMasterPort (I2C_SLV4) for the AK8963 probe over SPI.
    void slv4_start(std::uint8_t addr_rnw, std::uint8_t reg, std::uint8_t data_out) override;
    std::uint8_t mst_status() override;
    std::uint8_t slv4_data_in() override;
    std::string port_name() const override { return bus_->name(); }

    const InvMpuHw* hw_;
    std::unique_ptr<bus::RegisterBus> bus_;
    bus::AuxBusOpener open_aux_;
    bool spi_;
    InvTiming timing_;
    bool use_fifo_ = true;
    std::string mag_option_;  // "" = the variant's default
    Config cfg_;
    std::string warning_;
    std::vector<std::string> pending_warnings_;  // warning_, until the backend takes it
    bool probed_ = false;

    std::uint8_t user_ctrl_ = 0;  // USER_CTRL without the self-clearing reset bits
    std::uint8_t fifo_en_ = 0;
    std::size_t record_size_ = 14;
    std::vector<std::uint8_t> buf_;

    MagPath mag_path_ = MagPath::none;
    std::unique_ptr<MagDriver> mag_;
    Ak8963* ak8963_ = nullptr;       // mag_ when it is the in-package AK8963
    bool mag_frame_ak8963_ = false;  // map the AK8963's axes onto the MPU's
    std::size_t mag_every_ = 1;      // aux path: poll the mag every this many samples
    std::size_t since_mag_ = 0;

    std::uint64_t fifo_overflows_ = 0, not_ready_ = 0, mag_errors_ = 0;
};

}  // namespace imud::chips::inv
