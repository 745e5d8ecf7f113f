// TDK InvenSense ICM-20948 chip core (DS-000189 v1.3): four register banks behind REG_BANK_SEL
// (0x7f in every bank, register map; the current bank is cached so a bank is only written
// when it changes), WHO_AM_I 0xEA, gyro and accel dividers from 1.125 kHz (GYRO_SMPLRT_DIV,
// ACCEL_SMPLRT_DIV_1/2, bank 2, kept equal so one FIFO record holds both), ranges and DLPF in
// bank 2, FIFO in bank 0, and the AK09916 in the package: through the bypass on I2C, else
// through the I2C master (bank 3 I2C_SLV0 → EXT_SLV_SENS_DATA, SLV4 for the probe).
// The AK09916's axes differ from the accel/gyro axes (DS-000189 orientation of axes figure: y and
// z inverted); mag is delivered in the accel/gyro frame: (x_ak, -y_ak, -z_ak).
// URI keys: fifo=0|1, mag=ak09916|none, odr= accel_range= gyro_range= dlpf=.
// Units: acc m/s², gyr rad/s, mag µT, temp °C (T = (TEMP_OUT - 21)/333.87 + 21).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "devices/chips/chip_driver.hpp"
#include "devices/chips/invensense/ak09916.hpp"
#include "devices/chips/invensense/inv_aux_master.hpp"
#include "devices/chips/invensense/inv_common.hpp"

namespace imud::chips::inv {

class Icm20948 final : public ChipDriver, private AuxMasterPort {
public:
    enum class MagPath { none, master, aux };
    static constexpr std::uint8_t kWhoAmI = 0xea;

    explicit Icm20948(ChipArgs args, InvTiming timing = default_timing());
    ~Icm20948() override;

    void probe() override;
    std::string model() const override { return "icm20948"; }
    bool has_mag() const override { return mag_path_ != MagPath::none; }
    double odr_hz() const override;
    ChipReadResult read(std::vector<Sample>& out) override;
    std::vector<ControlInfo> controls() const override;
    ControlValue get_control(const std::string& name) const override;
    void set_control(const std::string& name, const ControlValue& value) override;
    std::map<std::string, std::uint64_t> stats() const override;
    /// AN-MPU-6500A-02's method with the bank-1 factory codes (inv_selftest.hpp;
    /// icm20948_selftest.cpp).
    SelfTestResult self_test() override;

    MagPath mag_path() const { return mag_path_; }
    std::size_t record_size() const { return record_size_; }

private:
    /// A register: its bank (0..3) and address in that bank.
    struct Reg {
        std::uint8_t bank, addr;
    };
    void select_bank(std::uint8_t bank);
    std::uint8_t rd(Reg r);
    void wr(Reg r, std::uint8_t v);
    void rd_block(Reg r, std::span<std::uint8_t> out, bool fifo);

    void apply_option(const std::string& key, const std::string& value);
    void reset();
    void write_config();
    void setup_mag();
    void start_fifo();
    void reset_fifo();
    void write_user_ctrl();
    bool st_read(std::array<std::int16_t, 6>& v);  // one self-test set, when RAW_DATA_0_RDY
    Sample decode_record(const std::uint8_t* rec);
    void poll_aux_mag(std::vector<Sample>& out, std::size_t first_new);
    ChipReadResult read_fifo(std::vector<Sample>& out);
    ChipReadResult read_registers(std::vector<Sample>& out);

    void slv4_start(std::uint8_t addr_rnw, std::uint8_t reg, std::uint8_t data_out) override;
    std::uint8_t mst_status() override;
    std::uint8_t slv4_data_in() override;
    std::string port_name() const override { return bus_->name(); }

    std::unique_ptr<bus::RegisterBus> bus_;
    bus::AuxBusOpener open_aux_;
    bool spi_;
    InvTiming timing_;
    bool use_fifo_ = true;
    bool want_mag_ = true;
    std::uint8_t bank_ = 0xff;  // unknown until first written
    bool probed_ = false;

    std::uint8_t smplrt_div_ = 10;  // 1125 / 11 = 102.3 Hz
    std::size_t accel_fs_ = 1, gyro_fs_ = 2, dlpf_ = 3;

    std::uint8_t user_ctrl_ = 0;
    std::uint8_t fifo_en_1_ = 0;
    std::size_t record_size_ = 14;
    std::vector<std::uint8_t> buf_;

    MagPath mag_path_ = MagPath::none;
    std::unique_ptr<Ak09916> mag_;
    std::size_t mag_every_ = 1, since_mag_ = 0;
    std::uint64_t fifo_overflows_ = 0, not_ready_ = 0, mag_errors_ = 0;
};

extern const char* const kIcm20948OptionKeys[];
std::unique_ptr<ChipDriver> make_icm20948(ChipArgs args);

}  // namespace imud::chips::inv
