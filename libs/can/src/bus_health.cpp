#include "nav/can/bus_health.hpp"

#include <cstdio>

#include "nav/can/cannelloni.hpp"
#include "nav/can/slcan.hpp"

namespace nav::can {

const char* malformed_reason(std::uint32_t detail) {
  if (detail == malformed::udp_foreign_sender) return "datagram from another host than the remote";
  if (detail >= malformed::slcan_base) {
    return slcan_reason_text(static_cast<SlcanReason>(detail - malformed::slcan_base));
  }
  if (detail >= 1 && detail <= static_cast<std::uint32_t>(CannelloniStatus::too_large)) {
    return to_string(static_cast<CannelloniStatus>(detail));
  }
  return "undecodable input";
}

void fold_bus_events(BusHealth& h, const RxBatch& batch) noexcept {
  h.frames_received += batch.frame_count;
  for (std::size_t i = 0; i < batch.event_count; ++i) {
    const BusEvent& e = batch.events[i];
    h.last_event_time = e.time;
    switch (e.kind) {
      case BusEventKind::error_frame:
        ++h.error_frames;
        break;
      case BusEventKind::bus_off:
        h.bus_off = true;
        ++h.bus_off_events;
        break;
      case BusEventKind::restarted:
        h.bus_off = false;
        break;
      case BusEventKind::error_passive:
        ++h.error_passive_events;
        break;
      case BusEventKind::rx_overflow:
        ++h.rx_overflows;
        break;
      case BusEventKind::malformed_input:
        if (h.malformed_inputs == 0) h.first_malformed_detail = e.detail;
        ++h.malformed_inputs;
        break;
      case BusEventKind::device_lost:
        h.device_lost = true;
        break;
      case BusEventKind::sequence_gap:
        ++h.sequence_gaps;
        h.datagrams_missing += e.detail;
        break;
      case BusEventKind::adapter_error:
        ++h.adapter_errors;
        break;
      case BusEventKind::error_warning:
      case BusEventKind::adapter_status:
      case BusEventKind::end_of_log:
        break;
    }
  }
}

std::string describe_bus_health(const std::string& bus_name, const BusHealth& h) {
  char text[512];
  int n = std::snprintf(text, sizeof text, "%s: bus health: %llu frames received, %u malformed",
                        bus_name.c_str(), static_cast<unsigned long long>(h.frames_received),
                        h.malformed_inputs);
  std::string s(text, static_cast<std::size_t>(n > 0 ? n : 0));
  if (h.malformed_inputs > 0) {
    s += " (first: ";
    s += malformed_reason(h.first_malformed_detail);
    s += ")";
  }
  n = std::snprintf(text, sizeof text, ", %u error frames, %u sequence gaps", h.error_frames,
                    h.sequence_gaps);
  s.append(text, static_cast<std::size_t>(n > 0 ? n : 0));
  if (h.sequence_gaps > 0) {
    n = std::snprintf(text, sizeof text, " (%llu datagrams missing)",
                      static_cast<unsigned long long>(h.datagrams_missing));
    s.append(text, static_cast<std::size_t>(n > 0 ? n : 0));
  }
  const auto add = [&](std::uint32_t count, const char* what) {
    if (count == 0) return;
    n = std::snprintf(text, sizeof text, ", %u %s", count, what);
    s.append(text, static_cast<std::size_t>(n > 0 ? n : 0));
  };
  add(h.rx_overflows, "receive overflows");
  add(h.error_passive_events, "error-passive events");
  add(h.bus_off_events, "bus-off events");
  add(h.adapter_errors, "adapter errors");
  if (h.device_lost) s += ", device lost";
  return s;
}

std::vector<std::string> bus_health_news(const BusHealth& before, const BusHealth& now,
                                         const std::string& bus_name) {
  std::vector<std::string> news;
  if (before.malformed_inputs == 0 && now.malformed_inputs > 0) {
    news.push_back(bus_name + ": malformed input dropped: " +
                   malformed_reason(now.first_malformed_detail) + " (further ones counted)");
  }
  if (before.error_frames == 0 && now.error_frames > 0) {
    news.push_back(bus_name + ": error frame (further ones counted)");
  }
  if (before.sequence_gaps == 0 && now.sequence_gaps > 0) {
    news.push_back(bus_name + ": cannelloni sequence gap, " +
                   std::to_string(now.datagrams_missing) +
                   " datagrams missing (further ones counted)");
  }
  return news;
}

}  // namespace nav::can
