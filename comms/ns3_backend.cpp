// C++17: ns-3 3.37's headers do not compile as C++20 (comms/CMakeLists.txt builds this file so),
// into the module libwmsim_ns3.so (comms/ns3_backend.hpp).
#include "comms/ns3_backend.hpp"

#include <cstring>

#include <ns3/core-module.h>
#include <ns3/internet-module.h>
#include <ns3/mobility-module.h>
#include <ns3/network-module.h>
#include <ns3/propagation-module.h>
#include <ns3/wifi-module.h>

namespace wmsim::ns3b {

namespace {
bool g_alive = false;
constexpr std::uint16_t kPort = 9000;
constexpr std::uint16_t kBackgroundSender = 0xffff;
constexpr std::uint32_t kHeaderBytes = 8;  // sender (2), padding (2), seq (4)
}  // namespace

struct Backend {
  explicit Backend(const Config& config);
  ~Backend();
  Backend(const Backend&) = delete;
  Backend& operator=(const Backend&) = delete;

  Config config;
  ns3::NodeContainer robots, background, ap;
  std::vector<ns3::Ptr<ns3::Socket>> sockets;  // robots first, then the background stations
  std::vector<ns3::Ptr<ns3::UniformRandomVariable>> jitter;
  std::vector<ns3::Ptr<ns3::ExponentialRandomVariable>> gaps;
  std::vector<Reception> received;
  std::vector<std::uint8_t> buffer;

  void receive(int me, ns3::Ptr<ns3::Socket> socket) {
    ns3::Address from;
    while (ns3::Ptr<ns3::Packet> p = socket->RecvFrom(from)) {
      if (me >= config.robots || p->GetSize() < kHeaderBytes) continue;
      std::uint8_t h[kHeaderBytes];
      p->CopyData(h, kHeaderBytes);
      std::uint16_t sender;
      std::uint32_t seq;
      std::memcpy(&sender, h, 2);
      std::memcpy(&seq, h + 4, 4);
      if (sender == kBackgroundSender || static_cast<int>(sender) == me) continue;
      received.push_back({me, static_cast<int>(sender), seq, ns3::Simulator::Now().GetNanoSeconds()});
    }
  }

  void transmit(int station, std::uint16_t sender, std::uint32_t seq, std::uint32_t bytes) {
    buffer.assign(std::max(bytes, kHeaderBytes), 0);
    std::memcpy(buffer.data(), &sender, 2);
    std::memcpy(buffer.data() + 4, &seq, 4);
    sockets[static_cast<std::size_t>(station)]->SendTo(
        buffer.data(), static_cast<std::uint32_t>(buffer.size()), 0,
        ns3::InetSocketAddress(ns3::Ipv4Address("255.255.255.255"), kPort));
  }

  void background_send(int k) {
    transmit(config.robots + k, kBackgroundSender, 0, config.background_bytes);
    ns3::Simulator::Schedule(ns3::Seconds(gaps[static_cast<std::size_t>(k)]->GetValue()), &Backend::background_send,
                             this, k);
  }
};

Backend::Backend(const Config& c) : config(c) {
  g_alive = true;
  Backend& m = *this;
  using namespace ns3;
  // Every random stream of the simulation comes from the run's seed.
  RngSeedManager::SetSeed(static_cast<std::uint32_t>(c.seed % 4294967291ULL) + 1u);
  RngSeedManager::SetRun(c.seed / 4294967291ULL + 1u);

  const int n_bg = static_cast<int>(c.background.size());
  m.robots.Create(static_cast<std::uint32_t>(c.robots));
  m.background.Create(static_cast<std::uint32_t>(n_bg));
  NodeContainer stations(m.robots, m.background);
  if (c.access_point) m.ap.Create(1);

  WifiHelper wifi;
  wifi.SetStandard(WIFI_STANDARD_80211n);
  wifi.SetRemoteStationManager("ns3::ConstantRateWifiManager", "DataMode", StringValue(c.data_mode), "ControlMode",
                               StringValue(c.broadcast_mode), "NonUnicastMode", StringValue(c.broadcast_mode));
  YansWifiChannelHelper channel;
  channel.SetPropagationDelay("ns3::ConstantSpeedPropagationDelayModel");
  channel.AddPropagationLoss("ns3::LogDistancePropagationLossModel", "Exponent", DoubleValue(c.path_loss_exponent),
                             "ReferenceLoss", DoubleValue(c.reference_loss_db));
  if (c.rayleigh_fading)
    channel.AddPropagationLoss("ns3::NakagamiPropagationLossModel", "m0", DoubleValue(1.0), "m1", DoubleValue(1.0),
                               "m2", DoubleValue(1.0));
  YansWifiPhyHelper phy;
  phy.SetChannel(channel.Create());
  phy.Set("TxPowerStart", DoubleValue(c.tx_power_dbm));
  phy.Set("TxPowerEnd", DoubleValue(c.tx_power_dbm));
  WifiMacHelper mac;
  NetDeviceContainer devices, ap_device;
  if (c.access_point) {
    const Ssid ssid("wmsim");
    mac.SetType("ns3::StaWifiMac", "Ssid", SsidValue(ssid));
    devices = wifi.Install(phy, mac, stations);
    mac.SetType("ns3::ApWifiMac", "Ssid", SsidValue(ssid));
    ap_device = wifi.Install(phy, mac, m.ap);
  } else {
    mac.SetType("ns3::AdhocWifiMac");
    devices = wifi.Install(phy, mac, stations);
  }
  // Fixed stream numbers: the draws depend on the seed alone, not on what ns-3 made before.
  std::int64_t stream = 1000;
  stream += wifi.AssignStreams(devices, stream);
  if (c.access_point) stream += wifi.AssignStreams(ap_device, stream);

  MobilityHelper mobility;
  mobility.SetMobilityModel("ns3::ConstantPositionMobilityModel");
  mobility.Install(stations);
  if (c.access_point) {
    mobility.Install(m.ap);
    m.ap.Get(0)->GetObject<MobilityModel>()->SetPosition(Vector(c.ap_x, c.ap_y, c.antenna_height));
  }
  for (int k = 0; k < n_bg; ++k) {
    const auto& p = c.background[static_cast<std::size_t>(k)];
    m.background.Get(static_cast<std::uint32_t>(k))
        ->GetObject<MobilityModel>()
        ->SetPosition(Vector(p.first, p.second, c.antenna_height));
  }

  InternetStackHelper internet;
  internet.Install(stations);
  if (c.access_point) internet.Install(m.ap);
  Ipv4AddressHelper ip;
  ip.SetBase("10.1.0.0", "255.255.0.0");
  ip.Assign(devices);
  if (c.access_point) ip.Assign(ap_device);

  for (std::uint32_t i = 0; i < stations.GetN(); ++i) {
    Ptr<Socket> s = Socket::CreateSocket(stations.Get(i), UdpSocketFactory::GetTypeId());
    s->SetAllowBroadcast(true);
    s->Bind(InetSocketAddress(Ipv4Address::GetAny(), kPort));
    s->SetRecvCallback(MakeCallback(&Backend::receive, &m).Bind(static_cast<int>(i)));
    m.sockets.push_back(s);
  }
  for (int i = 0; i < c.robots; ++i) {
    Ptr<UniformRandomVariable> u = CreateObject<UniformRandomVariable>();
    u->SetAttribute("Min", DoubleValue(0.0));
    u->SetAttribute("Max", DoubleValue(c.send_jitter_s));
    u->SetStream(stream++);
    m.jitter.push_back(u);
  }
  for (int k = 0; k < n_bg; ++k) {
    Ptr<ExponentialRandomVariable> e = CreateObject<ExponentialRandomVariable>();
    e->SetAttribute("Mean", DoubleValue(c.background_rate_hz > 0.0 ? 1.0 / c.background_rate_hz : 1e9));
    e->SetStream(stream++);
    m.gaps.push_back(e);
    if (c.background_rate_hz > 0.0) Simulator::Schedule(Seconds(e->GetValue()), &Backend::background_send, &m, k);
  }
}

Backend::~Backend() {
  sockets.clear();
  ns3::Simulator::Destroy();
  g_alive = false;
}

namespace {

Backend* create(const Config& c, std::string* error) {
  if (g_alive) {
    *error = "ns-3: one simulation at a time per process";
    return nullptr;
  }
  return new Backend(c);
}

void destroy(Backend* b) { delete b; }

void set_position(Backend* b, int robot, double x, double y) {
  b->robots.Get(static_cast<std::uint32_t>(robot))
      ->GetObject<ns3::MobilityModel>()
      ->SetPosition(ns3::Vector(x, y, b->config.antenna_height));
}

void advance_to(Backend* b, std::int64_t t_ns, std::vector<Reception>& out) {
  const ns3::Time until = ns3::NanoSeconds(t_ns);
  if (until > ns3::Simulator::Now()) {
    ns3::Simulator::Stop(until - ns3::Simulator::Now());
    ns3::Simulator::Run();
  }
  out.insert(out.end(), b->received.begin(), b->received.end());
  b->received.clear();
}

void send(Backend* b, int sender, std::uint32_t seq, std::int64_t t_ns, std::uint32_t bytes) {
  Backend& m = *b;
  const ns3::Time at = ns3::NanoSeconds(t_ns) + ns3::Seconds(m.jitter[static_cast<std::size_t>(sender)]->GetValue());
  ns3::Simulator::Schedule(at - ns3::Simulator::Now(), &Backend::transmit, &m, sender,
                           static_cast<std::uint16_t>(sender), seq, bytes);
}

constexpr Api kApi{kApiVersion, WMSIM_NS3_SOURCES, &create, &destroy, &set_position, &advance_to, &send};

}  // namespace

}  // namespace wmsim::ns3b

extern "C" const wmsim::ns3b::Api* wmsim_ns3_api() { return &wmsim::ns3b::kApi; }
