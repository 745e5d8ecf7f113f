// scan_i2c() over a bus of chip models: the identities found at their addresses, nothing
// written, absent addresses skipped; every signature names a table row.
#include "devices/chips/chip_scan.hpp"

#include <map>

#include <gtest/gtest.h>

#include "devices/chips/chip_driver.hpp"
#include "tests/chip_models/icm42688_model.hpp"
#include "tests/chip_models/lsm6dsx_model.hpp"
#include "tests/chip_models/mmc5983ma_model.hpp"
#include "tests/chip_models/st_mag_models.hpp"

namespace imud {
namespace {

using models::ModelBus;

/// A model's bus that counts the writes into the scan's tally (the scan closes its buses).
class CountingBus final : public bus::RegisterBus {
public:
    CountingBus(models::RegisterModel& m, int& writes) : inner_(m, "i2c-1"), writes_(writes) {}
    std::string name() const override { return inner_.name(); }
    std::size_t max_burst() const override { return inner_.max_burst(); }
    void read(std::uint8_t reg, std::span<std::uint8_t> out) override { inner_.read(reg, out); }
    void write(std::uint8_t reg, std::span<const std::uint8_t> d) override {
        ++writes_;
        inner_.write(reg, d);
    }

private:
    ModelBus inner_;
    int& writes_;
};

struct ScanBus {
    chips::ScanOpener opener() {
        return [this](std::uint8_t a) -> std::unique_ptr<bus::RegisterBus> {
            const auto it = at.find(a);
            if (it == at.end()) throw bus::BusError("i2c-1@" + std::to_string(a) + ": NACK");
            return std::make_unique<CountingBus>(*it->second, writes);
        };
    }
    std::map<std::uint8_t, models::RegisterModel*> at;
    int writes = 0;
};

TEST(ChipScan, FindsEachChipAtItsAddressAndWritesNothing) {
    models::Icm42688Model icm;
    models::Lsm6dsxModel dsox(0x6c);
    models::Lsm6dsxModel dhcx(0x6b);
    models::Lis3mdlModel lis3;
    models::Mmc5983maModel mmc;
    ScanBus sb;
    sb.at = {{0x69, &icm}, {0x6a, &dsox}, {0x6b, &dhcx}, {0x1c, &lis3}, {0x30, &mmc}};
    const auto hits = chips::scan_i2c(sb.opener());
    std::vector<std::pair<int, std::string>> got;
    for (const auto& h : hits) got.emplace_back(h.address, h.row);
    const std::vector<std::pair<int, std::string>> want = {{0x1c, "lis3mdl_1c"},
                                                           {0x30, "mmc5983ma"},
                                                           {0x69, "icm42688"},
                                                           {0x6a, "lsm6dsox"},
                                                           {0x6b, "ism330dhcx"}};
    EXPECT_EQ(got, want);
    EXPECT_EQ(sb.writes, 0);
}

TEST(ChipScan, SignaturesNameTableRows) {
    for (const auto& s : chips::scan_signatures()) {
        if (s.mag)
            EXPECT_NO_THROW(chips::find_mag(s.row)) << s.row;
        else
            EXPECT_NO_THROW(chips::find_chip(s.row)) << s.row;
    }
}

TEST(ChipScan, Icm42605AndLis2mdl) {
    models::Icm42688Model icm;
    icm.who_am_i = 0x42;
    icm.reset();
    models::Lis2mdlModel lis2;
    ScanBus sb;
    sb.at = {{0x68, &icm}, {0x1e, &lis2}};
    const auto hits = chips::scan_i2c(sb.opener());
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_EQ(hits[0].row, "lis2mdl");
    EXPECT_TRUE(hits[0].mag);
    EXPECT_EQ(hits[1].row, "icm42605");
}

}  // namespace
}  // namespace imud
