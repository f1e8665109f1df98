#include "lidar_completion/sim/kitti.h"

#include <tinyxml2.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "lidar_completion/core/io.h"
#include "lidar_completion/core/parse_number.h"

namespace lidar_completion {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, int line, const std::string& what) {
  throw KittiFormatError(path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         what);
}

std::vector<double> numbers(const std::string& text, const std::string& path, int line) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    const std::optional<double> v = parseWholeNumber(word);
    if (!v)
      fail(path, line, "'" + word + "' is not a number");
    out.push_back(*v);
  }
  return out;
}

/// Days since 1970-01-01 of a proleptic Gregorian date (no time zone involved).
long daysFromCivil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<long>(doe) - 719468;
}

const tinyxml2::XMLElement* child(const tinyxml2::XMLElement* parent, const char* name,
                                  const std::string& path) {
  const tinyxml2::XMLElement* e = parent->FirstChildElement(name);
  if (!e)
    fail(path, parent->GetLineNum(), std::string("<") + parent->Name() + "> has no <" + name + ">");
  return e;
}

double number(const tinyxml2::XMLElement* parent, const char* name, const std::string& path) {
  const tinyxml2::XMLElement* e = child(parent, name, path);
  double v = 0;
  if (e->QueryDoubleText(&v) != tinyxml2::XML_SUCCESS || !std::isfinite(v)) {
    fail(path, e->GetLineNum(), std::string("<") + name + "> is not a number");
  }
  return v;
}

int integer(const tinyxml2::XMLElement* parent, const char* name, const std::string& path) {
  const tinyxml2::XMLElement* e = child(parent, name, path);
  int v = 0;
  if (e->QueryIntText(&v) != tinyxml2::XML_SUCCESS)
    fail(path, e->GetLineNum(), std::string("<") + name + "> is not an integer");
  return v;
}

/// The items of a boost-serialised sequence, checked against its <count>.
std::vector<const tinyxml2::XMLElement*> items(const tinyxml2::XMLElement* sequence,
                                               const std::string& path) {
  const int count = integer(sequence, "count", path);
  std::vector<const tinyxml2::XMLElement*> out;
  for (auto* e = sequence->FirstChildElement("item"); e; e = e->NextSiblingElement("item"))
    out.push_back(e);
  if (static_cast<int>(out.size()) != count) {
    fail(path, sequence->GetLineNum(),
         "<count> says " + std::to_string(count) + " items, found " + std::to_string(out.size()) +
             " (truncated file?)");
  }
  return out;
}

std::string findCalibration(const fs::path& drive, const std::string& name) {
  for (const fs::path& dir : {drive, drive.parent_path()}) {
    if (fs::exists(dir / name))
      return (dir / name).string();
  }
  return {};
}

}  // namespace

KittiSweep readKittiVelodyne(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    fail(path, 0, "cannot open the velodyne sweep");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() % 16 != 0) {
    fail(path, 0,
         "size " + std::to_string(bytes.size()) +
             " is not a multiple of 16 bytes (x y z reflectance "
             "float32): truncated file?");
  }
  KittiSweep sweep;
  const std::size_t n = bytes.size() / 16;
  sweep.points.resize(n);
  sweep.reflectance.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float v[4];
    std::memcpy(v, bytes.data() + 16 * i, 16);
    sweep.points[i] = {v[0], v[1], v[2]};
    sweep.reflectance[i] = v[3];
  }
  return sweep;
}

void writeKittiVelodyne(const std::string& path, const KittiSweep& sweep) {
  std::ofstream out(path, std::ios::binary);
  for (std::size_t i = 0; i < sweep.points.size(); ++i) {
    const float v[4] = {static_cast<float>(sweep.points[i].x()),
                        static_cast<float>(sweep.points[i].y()),
                        static_cast<float>(sweep.points[i].z()), sweep.reflectance[i]};
    out.write(reinterpret_cast<const char*>(v), sizeof v);
  }
  if (!out)
    fail(path, 0, "write failed");
}

std::vector<double> readKittiTimestamps(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    fail(path, 0, "cannot open the timestamps");
  std::vector<double> stamps;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty())
      continue;
    int y, mo, d, h, mi;
    char sep[6];
    double s;
    std::istringstream fields(line);
    if (!(fields >> y >> sep[0] >> mo >> sep[1] >> d >> h >> sep[2] >> mi >> sep[3] >> s) ||
        sep[0] != '-' || sep[1] != '-' || sep[2] != ':' || sep[3] != ':' || mo < 1 || mo > 12 ||
        d < 1 || d > 31) {
      fail(path, number, "expected 'YYYY-MM-DD hh:mm:ss.fffffffff', got '" + line + "'");
    }
    stamps.push_back(
        static_cast<double>(daysFromCivil(y, static_cast<unsigned>(mo), static_cast<unsigned>(d))) *
            86400.0 +
        h * 3600.0 + mi * 60.0 + s);
  }
  return stamps;
}

std::string formatKittiTimestamp(double seconds) {
  const auto whole = static_cast<std::time_t>(std::floor(seconds));
  long nanoseconds = std::lround((seconds - static_cast<double>(whole)) * 1e9);
  std::time_t second = whole;
  if (nanoseconds >= 1000000000L) {  // rounded up to the next second
    nanoseconds -= 1000000000L;
    ++second;
  }
  std::tm utc{};
  gmtime_r(&second, &utc);
  char line[64];
  std::snprintf(line, sizeof line, "%04d-%02d-%02d %02d:%02d:%02d.%09ld", utc.tm_year + 1900,
                utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec, nanoseconds);
  return line;
}

OxtsPacket readKittiOxts(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    fail(path, 0, "cannot open the OXTS packet");
  std::vector<double> v;
  std::string line;
  int line_number = 0;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::vector<double> values = numbers(line, path, number);
    if (values.empty())
      continue;
    if (!v.empty())
      fail(path, number, "one packet per file: a second line of numbers");
    v = values;
    line_number = number;
  }
  if (v.size() != 30) {
    fail(path, line_number,
         "an OXTS packet needs 30 numbers (lat lon alt roll pitch yaw ...), found " +
             std::to_string(v.size()) + " (truncated file?)");
  }
  OxtsPacket p{v[0], v[1], v[2], v[3], v[4], v[5], {}};
  std::copy(v.begin() + 6, v.end(), p.rest.begin());
  if (std::abs(p.lat) > 85 || std::abs(p.lon) > 180)  // 85: where the projection still holds
    fail(path, line_number,
         "latitude beyond 85 or longitude beyond 180 degrees (degrees expected)");
  if (std::abs(p.roll) > 2 * M_PI || std::abs(p.pitch) > 2 * M_PI || std::abs(p.yaw) > 2 * M_PI)
    fail(path, line_number, "roll, pitch or yaw beyond 2 pi (radians expected)");
  return p;
}

void writeKittiOxts(const std::string& path, const OxtsPacket& packet) {
  std::ofstream out(path);
  out << std::setprecision(15) << packet.lat << ' ' << packet.lon << ' ' << packet.alt << ' '
      << packet.roll << ' ' << packet.pitch << ' ' << packet.yaw;
  for (double v : packet.rest)
    out << ' ' << v;
  out << '\n';
  if (!out)
    fail(path, 0, "write failed");
}

namespace {
constexpr double kEarthRadius = 6378137.0;  // metres, the devkit's (WGS84's equatorial radius)
constexpr double kDegree = M_PI / 180.0;
}  // namespace

Eigen::Vector3d OxtsProjection::toLocal(double lat, double lon, double alt) const {
  const double scale = std::cos(lat0 * kDegree) * kEarthRadius;
  const auto northing = [&](double latitude) {
    return scale * std::log(std::tan((90.0 + latitude) * kDegree / 2));
  };
  return {scale * (lon - lon0) * kDegree, northing(lat) - northing(lat0), alt - alt0};
}

Eigen::Vector3d OxtsProjection::toGeodetic(const Eigen::Vector3d& local) const {
  const double scale = std::cos(lat0 * kDegree) * kEarthRadius;
  const double northing = scale * std::log(std::tan((90.0 + lat0) * kDegree / 2)) + local.y();
  const double lat = 2 * std::atan(std::exp(northing / scale)) / kDegree - 90.0;
  return {lat, lon0 + local.x() / scale / kDegree, alt0 + local.z()};
}

std::vector<RigidTransform> oxtsPoses(const std::vector<OxtsPacket>& packets) {
  std::vector<RigidTransform> poses;
  if (packets.empty())
    return poses;
  const OxtsProjection projection{packets[0].lat, packets[0].lon, packets[0].alt};
  for (const OxtsPacket& p : packets) {
    RigidTransform pose;
    pose.rotation = (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(p.pitch, Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(p.roll, Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
    pose.translation = projection.toLocal(p.lat, p.lon, p.alt);
    poses.push_back(pose);
  }
  return poses;
}

OxtsPacket oxtsPacket(const OxtsProjection& projection, const RigidTransform& pose) {
  const Eigen::Vector3d geodetic = projection.toGeodetic(pose.translation);
  const Eigen::Matrix3d& r = pose.rotation;
  OxtsPacket p;
  p.lat = geodetic.x();
  p.lon = geodetic.y();
  p.alt = geodetic.z();
  // R = Rz(yaw) Ry(pitch) Rx(roll): r20 = -sin(pitch), r21 = cos(pitch) sin(roll), ...
  p.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  p.roll = std::atan2(r(2, 1), r(2, 2));
  p.yaw = std::atan2(r(1, 0), r(0, 0));
  return p;
}

RigidTransform readKittiRigidCalibration(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    fail(path, 0, "cannot open the calibration file");
  RigidTransform t;
  bool have_r = false, have_t = false;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto colon = line.find(':');
    if (colon == std::string::npos)
      continue;
    const std::string key = line.substr(0, colon);
    if (key == "R") {
      const auto v = numbers(line.substr(colon + 1), path, number);
      if (v.size() != 9)
        fail(path, number, "R needs 9 numbers, got " + std::to_string(v.size()));
      for (int i = 0; i < 9; ++i)
        t.rotation(i / 3, i % 3) = v[static_cast<std::size_t>(i)];
      if ((t.rotation * t.rotation.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3) {
        fail(path, number, "R is not a rotation matrix");
      }
      have_r = true;
    } else if (key == "T") {
      const auto v = numbers(line.substr(colon + 1), path, number);
      if (v.size() != 3)
        fail(path, number, "T needs 3 numbers, got " + std::to_string(v.size()));
      t.translation = {v[0], v[1], v[2]};
      have_t = true;
    }
  }
  if (!have_r || !have_t)
    fail(path, 0, "needs an 'R:' and a 'T:' line");
  return t;
}

OrientedBox Tracklet::box(int frame) const {
  if (!covers(frame))
    throw std::out_of_range("tracklet does not cover frame " + std::to_string(frame));
  const TrackletPose& p = poses[static_cast<std::size_t>(frame - first_frame)];
  OrientedBox b;
  b.center = Eigen::Vector3d(p.tx, p.ty, p.tz + h / 2);  // KITTI gives the bottom-face centre
  b.length = l;
  b.width = w;
  b.height = h;
  b.yaw = p.rz;
  return b;
}

std::vector<Tracklet> readKittiTracklets(const std::string& path) {
  tinyxml2::XMLDocument doc;
  const auto status = doc.LoadFile(path.c_str());
  if (status == tinyxml2::XML_ERROR_FILE_NOT_FOUND)
    fail(path, 0, "no such tracklet file");
  if (status != tinyxml2::XML_SUCCESS)
    fail(path, doc.ErrorLineNum(), std::string("malformed XML: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* root = doc.FirstChildElement("boost_serialization");
  if (!root)
    fail(path, 1, "not a KITTI tracklet file (no <boost_serialization>)");
  const tinyxml2::XMLElement* list = child(root, "tracklets", path);
  std::vector<Tracklet> tracklets;
  for (const auto* item : items(list, path)) {
    Tracklet t;
    const auto* type = child(item, "objectType", path);
    t.object_type = type->GetText() ? type->GetText() : "";
    t.h = number(item, "h", path);
    t.w = number(item, "w", path);
    t.l = number(item, "l", path);
    if (!(t.h > 0 && t.w > 0 && t.l > 0))
      fail(path, item->GetLineNum(), "box sizes h, w, l must be > 0");
    t.first_frame = integer(item, "first_frame", path);
    if (t.first_frame < 0)
      fail(path, item->GetLineNum(), "first_frame must be >= 0");
    for (const auto* pose : items(child(item, "poses", path), path)) {
      TrackletPose p;
      p.tx = number(pose, "tx", path);
      p.ty = number(pose, "ty", path);
      p.tz = number(pose, "tz", path);
      p.rx = number(pose, "rx", path);
      p.ry = number(pose, "ry", path);
      p.rz = number(pose, "rz", path);
      p.state = integer(pose, "state", path);
      p.occlusion = integer(pose, "occlusion", path);
      p.truncation = integer(pose, "truncation", path);
      t.poses.push_back(p);
    }
    tracklets.push_back(std::move(t));
  }
  return tracklets;
}

void writeKittiTracklets(const std::string& path, const std::vector<Tracklet>& tracklets) {
  std::ofstream out(path);
  out << std::setprecision(9);
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"yes\" ?>\n<!DOCTYPE "
         "boost_serialization>\n"
      << "<boost_serialization signature=\"serialization::archive\" version=\"9\">\n"
      << "<tracklets class_id=\"0\" tracking_level=\"0\" version=\"0\">\n"
      << "\t<count>" << tracklets.size() << "</count>\n\t<item_version>1</item_version>\n";
  bool first = true;
  for (const auto& t : tracklets) {
    out << "\t<item" << (first ? " class_id=\"1\" tracking_level=\"0\" version=\"1\"" : "") << ">\n"
        << "\t\t<objectType>" << t.object_type << "</objectType>\n\t\t<h>" << t.h << "</h>\n\t\t<w>"
        << t.w << "</w>\n\t\t<l>" << t.l << "</l>\n\t\t<first_frame>" << t.first_frame
        << "</first_frame>\n"
        << "\t\t<poses" << (first ? " class_id=\"2\" tracking_level=\"0\" version=\"0\"" : "")
        << ">\n"
        << "\t\t\t<count>" << t.poses.size() << "</count>\n\t\t\t<item_version>2</item_version>\n";
    bool first_pose = true;
    for (const auto& p : t.poses) {
      out << "\t\t\t<item"
          << (first && first_pose ? " class_id=\"3\" tracking_level=\"0\" version=\"2\"" : "")
          << ">\n"
          << "\t\t\t\t<tx>" << p.tx << "</tx>\n\t\t\t\t<ty>" << p.ty << "</ty>\n\t\t\t\t<tz>"
          << p.tz << "</tz>\n"
          << "\t\t\t\t<rx>" << p.rx << "</rx>\n\t\t\t\t<ry>" << p.ry << "</ry>\n\t\t\t\t<rz>"
          << p.rz << "</rz>\n"
          << "\t\t\t\t<state>" << p.state << "</state>\n\t\t\t\t<occlusion>" << p.occlusion
          << "</occlusion>\n"
          << "\t\t\t\t<occlusion_kf>0</occlusion_kf>\n\t\t\t\t<truncation>" << p.truncation
          << "</truncation>\n"
          << "\t\t\t\t<amt_occlusion>-1</amt_occlusion>\n\t\t\t\t<amt_occlusion_kf>-1</"
             "amt_occlusion_kf>\n"
          << "\t\t\t\t<amt_border_l>-1</amt_border_l>\n\t\t\t\t<amt_border_r>-1</amt_border_r>\n"
          << "\t\t\t\t<amt_border_kf>-1</amt_border_kf>\n\t\t\t</item>\n";
      first_pose = false;
    }
    out << "\t\t</poses>\n\t\t<finished>1</finished>\n\t</item>\n";
    first = false;
  }
  out << "</tracklets>\n</boost_serialization>\n";
  if (!out)
    fail(path, 0, "write failed");
}

namespace {

/// Index of the packet nearest in time to each sweep; fails for a sweep with none within
/// KittiDrive::kMaxOxtsOffset.
std::vector<std::size_t> nearestPackets(const std::vector<double>& sweeps,
                                        const std::vector<double>& packets,
                                        const std::string& path) {
  if (packets.empty())
    fail(path, 0, "no OXTS packets");
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < sweeps.size(); ++k) {
    // The first packet at or after the sweep, or the one before it when that is nearer.
    std::size_t best = static_cast<std::size_t>(
        std::lower_bound(packets.begin(), packets.end(), sweeps[k]) - packets.begin());
    if (best == packets.size() ||
        (best > 0 && sweeps[k] - packets[best - 1] < packets[best] - sweeps[k]))
      --best;
    if (std::abs(packets[best] - sweeps[k]) > KittiDrive::kMaxOxtsOffset) {
      fail(path, 0,
           "sweep " + std::to_string(k) + " has no OXTS packet within " +
               std::to_string(KittiDrive::kMaxOxtsOffset) + " s");
    }
    out.push_back(best);
  }
  return out;
}

/// oxts/data/<frame>.txt in frame order: each file's frame number and packet.
std::vector<std::pair<std::size_t, OxtsPacket>> readPacketFiles(const fs::path& data) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(data)) {
    if (e.path().extension() == ".txt")
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<std::pair<std::size_t, OxtsPacket>> packets;
  for (const auto& f : files) {
    const std::string stem = f.stem().string();
    if (stem.empty() || stem.size() > 18 ||
        stem.find_first_not_of("0123456789") != std::string::npos)
      fail(f.string(), 0, "not a frame-numbered packet (<frame>.txt, as 0000000042.txt)");
    packets.emplace_back(std::stoul(stem), readKittiOxts(f.string()));
  }
  return packets;
}

/// The OXTS packet of each sweep from <drive>/oxts: one packet per sweep (a sync drive), or the
/// packet nearest in time, its time the line of oxts/timestamps.txt its frame number names.
std::vector<OxtsPacket> readSweepPackets(const fs::path& oxts,
                                         const std::vector<double>& sweep_stamps) {
  const auto numbered = readPacketFiles(oxts / "data");
  std::vector<OxtsPacket> packets;
  for (const auto& [frame, packet] : numbered)
    packets.push_back(packet);
  if (packets.size() == sweep_stamps.size())
    return packets;
  const fs::path stamps = oxts / "timestamps.txt";
  if (!fs::exists(stamps)) {
    fail((oxts / "data").string(), 0,
         std::to_string(packets.size()) + " OXTS packets for " +
             std::to_string(sweep_stamps.size()) +
             " sweeps and no oxts/timestamps.txt to match them by");
  }
  const std::vector<double> lines = readKittiTimestamps(stamps.string());
  std::vector<double> packet_stamps;
  for (const auto& [frame, packet] : numbered) {
    if (frame >= lines.size()) {
      fail(stamps.string(), 0,
           "no line for packet " + std::to_string(frame) + " (" + std::to_string(lines.size()) +
               " lines)");
    }
    if (!packet_stamps.empty() && lines[frame] < packet_stamps.back())
      fail(stamps.string(), static_cast<int>(frame) + 1, "a time before the previous packet's");
    packet_stamps.push_back(lines[frame]);
  }
  std::vector<OxtsPacket> out;
  for (std::size_t i : nearestPackets(sweep_stamps, packet_stamps, stamps.string()))
    out.push_back(packets[i]);
  return out;
}

}  // namespace

KittiDrive KittiDrive::open(const std::string& directory, bool read_oxts) {
  const fs::path dir(directory);
  if (!fs::is_directory(dir))
    fail(directory, 0, "no such drive folder");
  const fs::path velodyne = dir / "velodyne_points";
  if (!fs::is_directory(velodyne / "data"))
    fail(directory, 0, "no velodyne_points/data folder (a KITTI raw drive?)");
  KittiDrive drive;
  drive.directory = directory;
  for (const auto& e : fs::directory_iterator(velodyne / "data")) {
    if (e.path().extension() == ".bin")
      drive.velodyne_files.push_back(e.path().string());
  }
  std::sort(drive.velodyne_files.begin(), drive.velodyne_files.end());
  if (drive.velodyne_files.empty())
    fail((velodyne / "data").string(), 0, "no .bin sweeps");
  const fs::path stamps = velodyne / "timestamps.txt";
  if (!fs::exists(stamps))
    fail(stamps.string(), 0, "missing (one timestamp per sweep)");
  drive.timestamps = readKittiTimestamps(stamps.string());
  if (drive.timestamps.size() != drive.velodyne_files.size()) {
    fail(stamps.string(), 0,
         std::to_string(drive.timestamps.size()) + " timestamps for " +
             std::to_string(drive.velodyne_files.size()) + " sweeps");
  }
  if (fs::exists(dir / "tracklet_labels.xml"))
    drive.tracklets = readKittiTracklets((dir / "tracklet_labels.xml").string());
  const std::string imu = findCalibration(dir, "calib_imu_to_velo.txt");
  if (!imu.empty()) {
    drive.imu_to_velo = readKittiRigidCalibration(imu);
    drive.has_imu_to_velo = true;
  }
  if (read_oxts && fs::is_directory(dir / "oxts" / "data")) {
    drive.oxts = readSweepPackets(dir / "oxts", drive.timestamps);
    drive.imu_poses = oxtsPoses(drive.oxts);
  }
  return drive;
}

BoxCorners readBoxCorners(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    fail(path, 0, "cannot open the box file");
  BoxCorners corners;
  std::string line;
  int row = 0;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto v = numbers(line, path, number);
    if (v.empty())
      continue;
    if (v.size() != 3)
      fail(path, number, "a corner needs 3 numbers");
    if (row >= 8)
      fail(path, number, "more than 8 corners");
    corners[static_cast<std::size_t>(row++)] = {v[0], v[1], v[2]};
  }
  if (row != 8)
    fail(path, 0, "needs 8 corners, found " + std::to_string(row));
  return corners;
}

void writeBoxCorners(const std::string& path, const BoxCorners& corners) {
  std::ofstream out(path);
  out << std::setprecision(9);
  for (const auto& c : corners)
    out << c.x() << ' ' << c.y() << ' ' << c.z() << '\n';
  if (!out)
    fail(path, 0, "write failed");
}

KittiCarSet KittiCarSet::open(const std::string& directory) {
  const fs::path dir(directory);
  if (!fs::is_directory(dir / "cars") || !fs::is_directory(dir / "bboxes")) {
    fail(directory, 0, "not PCN's KITTI layout (needs cars/ and bboxes/)");
  }
  KittiCarSet set;
  for (const auto& e : fs::directory_iterator(dir / "cars")) {
    if (e.path().extension() != ".pcd")
      continue;
    KittiCar car;
    car.id = e.path().stem().string();
    if (std::sscanf(car.id.c_str(), "frame_%d_car_%d", &car.frame, &car.index_in_frame) != 2) {
      fail(e.path().string(), 0, "name must be frame_<i>_car_<j>.pcd");
    }
    car.cloud_path = e.path().string();
    const fs::path box = dir / "bboxes" / (car.id + ".txt");
    if (!fs::exists(box))
      fail(box.string(), 0, "missing box for " + car.id);
    car.corners = readBoxCorners(box.string());
    set.cars.push_back(car);
  }
  std::sort(set.cars.begin(), set.cars.end(), [](const KittiCar& a, const KittiCar& b) {
    return std::make_pair(a.frame, a.index_in_frame) < std::make_pair(b.frame, b.index_in_frame);
  });
  if (fs::is_directory(dir / "tracklets")) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir / "tracklets"))
      files.push_back(e.path());
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      int ka = 0, kb = 0;
      std::sscanf(a.stem().string().c_str(), "tracklet_%d", &ka);
      std::sscanf(b.stem().string().c_str(), "tracklet_%d", &kb);
      return ka < kb;
    });
    for (const auto& f : files) {
      std::ifstream in(f);
      std::vector<std::string> ids;
      for (std::string id; in >> id;)
        ids.push_back(id);
      set.tracklets.push_back(ids);
    }
  }
  return set;
}

PointCloud KittiCarSet::cloud(std::size_t i) const {
  return dropZeroPadding(loadPointCloud(cars.at(i).cloud_path));
}

KittiCarExport exportKittiCars(const KittiDrive& drive, const std::string& out_directory,
                               const BoxCrop& crop) {
  crop.validate();
  const fs::path out(out_directory);
  for (const char* sub : {"cars", "bboxes", "tracklets"})
    fs::create_directories(out / sub);
  KittiCarExport summary;
  std::vector<std::vector<std::string>> per_tracklet(drive.tracklets.size());
  for (std::size_t f = 0; f < drive.velodyne_files.size(); ++f) {
    const int frame = static_cast<int>(f);
    bool any_tracklet = false;
    for (const auto& t : drive.tracklets)
      any_tracklet = any_tracklet || (t.object_type == "Car" && t.covers(frame));
    if (!any_tracklet)
      continue;
    const KittiSweep sweep = readKittiVelodyne(drive.velodyne_files[f]);
    int j = 0;
    for (std::size_t k = 0; k < drive.tracklets.size(); ++k) {
      const Tracklet& t = drive.tracklets[k];
      if (t.object_type != "Car" || !t.covers(frame))
        continue;
      const int truncation = t.poses[static_cast<std::size_t>(frame - t.first_frame)].truncation;
      if (truncation != toInt(KittiTruncation::in_image) &&
          truncation != toInt(KittiTruncation::truncated))
        continue;
      const OrientedBox box = t.box(frame);
      const PointCloud inside = cropToBox(sweep.points, box, crop);
      if (inside.empty())
        continue;
      const std::string id = "frame_" + std::to_string(frame) + "_car_" + std::to_string(j++);
      savePointCloud((out / "cars" / (id + ".pcd")).string(), inside);
      writeBoxCorners((out / "bboxes" / (id + ".txt")).string(), box.corners());
      per_tracklet[k].push_back(id);
      ++summary.cars;
    }
    ++summary.frames;
  }
  int k_out = 0;
  for (const auto& ids : per_tracklet) {
    if (ids.empty())
      continue;
    std::ofstream file(out / "tracklets" / ("tracklet_" + std::to_string(k_out++) + ".txt"));
    for (const auto& id : ids)
      file << id << "\n";
    ++summary.tracklets;
  }
  return summary;
}

}  // namespace lidar_completion
