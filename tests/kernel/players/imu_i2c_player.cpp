// kt-imu-i2c: plays an ICM-42688-P, an LSM6DSOX or a BNO055 on i2c-stub for the kernel tier's
// i2c-icm42688, i2c-lsm6dsox and i2c-bno055 cases. Like kt-mpu9250-i2c (i2c-stub is a passive
// register file), but it mirrors the driver's writes into the model every few milliseconds, not
// only once a sample: these chips' resets are polled by the driver (ICM INT_STATUS RESET_DONE,
// LSM6DSOX CTRL3_C SW_RESET) within tens of milliseconds, less than a sample period.
// Every period it hands the previous sample to the model as read (status bits clear), steps the
// model one sample along the known trajectory, copies it into the stub, pulses the gpio-sim line
// and logs the sample with the pulse's time window. Until the driver turns the sensors on
// (ODR 0) it produces no sample.
//
//   kt-imu-i2c --chip icm42688|lsm6dsox|bno055 --bus /dev/i2c-0 --pull /sys/.../sim_gpio0/pull
//              --truth truth.csv [--period-ms 50] [--mirror-ms 5] [--ready FILE]
#include <cstdio>
#include <ctime>
#include <exception>
#include <fstream>

#include <CLI/CLI.hpp>

#include "tests/kernel/players/gpio_sim_line.hpp"
#include "tests/kernel/players/guarded_main.hpp"
#include "tests/kernel/players/played_imu.hpp"
#include "tests/kernel/players/stub_mirror.hpp"
#include "tests/kernel/players/truth.hpp"

using namespace imud::kernel_tier;

namespace {

void sleep_until_ns(std::int64_t t_ns) {
    const timespec ts{static_cast<time_t>(t_ns / 1000000000), static_cast<long>(t_ns % 1000000000)};
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
    }
}

struct PlayedChip {
    std::uint8_t address;
    std::uint8_t reset_register;  // the driver's reset: handed to the model before the rest
};

}  // namespace

int run(int argc, char** argv) {
    CLI::App app{"plays an ICM-42688-P or LSM6DSOX on i2c-stub, data-ready on a gpio-sim line"};
    std::string chip_name, bus, pull, truth_path, ready;
    double period_ms = 50, mirror_ms = 5;
    app.add_option("--chip", chip_name, "icm42688 (at 0x68), lsm6dsox (at 0x6a), bno055 (at 0x28)")
        ->required()
        ->check(CLI::IsMember({"icm42688", "lsm6dsox", "bno055"}));
    app.add_option("--bus", bus, "/dev/i2c-N of i2c-stub")->required();
    app.add_option("--pull", pull, "the gpio-sim line's sysfs pull attribute")->required();
    app.add_option("--truth", truth_path, "truth log to write (CSV)")->required();
    app.add_option("--period-ms", period_ms, "time between samples [ms]")
        ->check(CLI::Range(5.0, 1000.0));
    app.add_option("--mirror-ms", mirror_ms, "time between copies of the driver's writes [ms]")
        ->check(CLI::Range(1.0, 100.0));
    app.add_option("--ready", ready, "file created once the chip's registers are in the stub");
    CLI11_PARSE(app, argc, argv);

    try {
        std::fprintf(stderr, "kt-imu-i2c: %s: %s\n", bus.c_str(),
                     adapter_has_plain_i2c(bus) ? "adapter does plain I2C (I2C_RDWR)"
                                                : "adapter is SMBus-only (no I2C_FUNC_I2C)");
        const bool icm = chip_name == "icm42688", bno = chip_name == "bno055";
        // The BNO055 is not reset by the driver: PAGE_ID stands in (it changes nothing).
        const PlayedChip pc = icm   ? PlayedChip{0x68, 0x11}
                              : bno ? PlayedChip{0x28, 0x07}
                                    : PlayedChip{0x6a, 0x12};
        auto chip = icm   ? make_played_icm42688()
                    : bno ? make_played_bno055()
                          : make_played_lsm6dsox();
        StubMirror imu(bus, pc.address, 0x80, chip->imu(),
                       [&](std::uint8_t r) { return chip->peek_imu(r); }, {}, {pc.reset_register});
        imu.push();
        GpioSimLine line(pull);
        TruthWriter truth(truth_path);
        if (!ready.empty()) std::ofstream(ready) << "ready\n";

        const auto period_ns = static_cast<std::int64_t>(period_ms * 1e6);
        const auto mirror_ns = static_cast<std::int64_t>(mirror_ms * 1e6);
        std::int64_t next = monotonic_ns() + period_ns;
        std::uint64_t k = 0;
        bool produced = false;
        double last_odr = 0;
        for (;;) {
            // Between samples: keep up with the driver's writes (resets, configuration).
            while (monotonic_ns() + mirror_ns < next) {
                imu.pull();
                imu.push();
                sleep_until_ns(monotonic_ns() + mirror_ns);
            }
            sleep_until_ns(next);
            next += period_ns;
            imu.pull();
            if (chip->odr_hz() != last_odr) {
                last_odr = chip->odr_hz();
                std::fprintf(stderr, "kt-imu-i2c: driver set ODR %.1f Hz (%llu register writes)\n",
                             last_odr, static_cast<unsigned long long>(imu.driver_writes()));
            }
            if (chip->odr_hz() <= 0) {
                imu.push();
                continue;  // sensors off: nothing to sample yet
            }
            if (produced) chip->consumed();  // the driver has read the previous sample
            TruthSample s = trajectory(k++);
            chip->advance_one(s);
            imu.push();
            line.pulse(s.pulse_lo_ns, s.pulse_hi_ns);
            truth.write(s);
            produced = true;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "kt-imu-i2c: %s\n", e.what());
        return 1;
    }
}

int main(int argc, char** argv) { return imud::kernel_tier::guarded_main(argc, argv, run); }
