#include "devices/hid/hid_sysfs.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>

#include "devices/device.hpp"
#include "devices/format_number.hpp"

namespace imud::hid {
namespace fs = std::filesystem;

std::string read_sysfs_line(const fs::path& p) {
    std::ifstream f(p);
    std::string s;
    std::getline(f, s);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
    return s;
}

std::string hidraw_name(const std::string& dev_path) {
    std::error_code ec;
    fs::path p = fs::canonical(dev_path, ec);
    if (ec) p = dev_path;  // a node that is gone still has a name
    const std::string name = p.filename().string();
    if (name.rfind("hidraw", 0) != 0 || name.size() == 6) return {};
    if (!std::all_of(name.begin() + 6, name.end(), [](char c) { return c >= '0' && c <= '9'; }))
        return {};
    return name;
}

std::optional<fs::path> hid_sysfs_dir(const std::string& sysfs_root, const std::string& name) {
    std::error_code ec;
    const fs::path dir = fs::canonical(fs::path(sysfs_root) / "class/hidraw" / name / "device", ec);
    if (ec) return std::nullopt;
    return dir;
}

std::vector<std::uint8_t> read_report_descriptor(const std::string& sysfs_root,
                                                 const std::string& name) {
    const fs::path p = fs::path(sysfs_root) / "class/hidraw" / name / "device/report_descriptor";
    std::ifstream f(p, std::ios::binary);
    if (!f) throw DeviceError(p.string() + ": cannot read the HID report descriptor");
    std::vector<std::uint8_t> out;
    char buf[512];
    while (f.read(buf, sizeof buf) || f.gcount() > 0) {
        out.insert(out.end(), buf, buf + f.gcount());
        if (out.size() > 4096)
            throw DeviceError(p.string() + ": report descriptor longer than 4096 bytes");
    }
    if (out.empty()) throw DeviceError(p.string() + ": empty HID report descriptor");
    return out;
}

std::optional<UsbIdentity> usb_identity_of(const fs::path& dir) {
    std::error_code ec;
    fs::path d = dir;
    for (int depth = 0; depth < 8 && d.has_parent_path() && d != d.root_path();
         ++depth, d = d.parent_path()) {
        if (!fs::exists(d / "idVendor", ec)) continue;
        const auto vid = parse_hex16(read_sysfs_line(d / "idVendor"));
        const auto pid = parse_hex16(read_sysfs_line(d / "idProduct"));
        if (!vid || !pid) return std::nullopt;
        UsbIdentity id;
        id.vid = *vid;
        id.pid = *pid;
        id.serial = read_sysfs_line(d / "serial");
        id.product = read_sysfs_line(d / "product");
        id.sysfs_name = d.filename().string();
        return id;
    }
    return std::nullopt;
}

std::vector<std::string> iio_devices_of_hid(const fs::path& hid_dir) {
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::directory_iterator it(hid_dir, ec), end; !ec && it != end; it.increment(ec)) {
        if (it->path().filename().string().rfind("HID-SENSOR-", 0) != 0) continue;
        std::error_code ec2;
        for (fs::directory_iterator jt(it->path(), ec2), jend; !ec2 && jt != jend;
             jt.increment(ec2)) {
            const std::string n = jt->path().filename().string();
            if (n.rfind("iio:device", 0) != 0) continue;
            const std::string iio_name = read_sysfs_line(jt->path() / "name");
            out.push_back(iio_name.empty() ? n : n + " (" + iio_name + ")");
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace imud::hid
