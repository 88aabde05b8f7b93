#include "hal/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dp::hal {

namespace {

bool is_link_down_errno(int err) noexcept {
  return err == ENETDOWN || err == ENODEV || err == ENXIO;
}

can_frame to_linux(const CanFrame& f) noexcept {
  can_frame out{};
  out.can_id = f.extended ? ((f.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (f.id & CAN_SFF_MASK);
  out.len = f.dlc;
  std::memcpy(&out.data[0], f.data.data(), f.dlc);
  return out;
}

}  // namespace

Status SocketCanConfig::set_interface(const char* name) noexcept {
  if (name == nullptr) {
    return Status::kInvalidArgument;
  }
  const std::size_t len = ::strnlen(name, interface.size());
  if (len == 0U || len >= interface.size()) {
    return Status::kInvalidArgument;
  }
  interface.fill('\0');
  std::memcpy(interface.data(), name, len);
  return Status::kOk;
}

Status SocketCanConfig::add_filter(const SocketCanFilter& filter) noexcept {
  if (filter_count >= kMaxFilters) {
    return Status::kCapacityExceeded;
  }
  filters[filter_count++] = filter;
  return Status::kOk;
}

SocketCanBus::~SocketCanBus() {
  close();
}

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) {
    (void)::close(fd_);
    fd_ = -1;
  }
}

Status SocketCanBus::open(const SocketCanConfig& config, const Clock& clock) noexcept {
  close();
  if (config.interface[0] == '\0' || config.filter_count > SocketCanConfig::kMaxFilters) {
    return Status::kInvalidArgument;
  }
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    last_errno_ = errno;
    return Status::kIoError;
  }
  auto fail = [&]() noexcept {
    last_errno_ = errno;
    (void)::close(fd);
    return Status::kIoError;
  };

  // Kernel-side acceptance filters: frames nobody reads never wake the loop.
  if (config.filter_count > 0U) {
    std::array<can_filter, SocketCanConfig::kMaxFilters> kf{};
    for (std::size_t i = 0U; i < config.filter_count; ++i) {
      const SocketCanFilter& f = config.filters[i];
      if (f.extended) {
        kf[i].can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
        kf[i].can_mask = (f.mask & CAN_EFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
      } else {
        kf[i].can_id = f.id & CAN_SFF_MASK;
        kf[i].can_mask = (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG;
      }
    }
    const auto len = static_cast<socklen_t>(sizeof(can_filter) * config.filter_count);
    if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(), len) != 0) {
      return fail();
    }
  }
  // Every error class: bus-off, restarts and controller problems must reach the alarms.
  const can_err_mask_t err_mask = config.error_frames ? CAN_ERR_MASK : 0U;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
    return fail();
  }
  const int own = config.receive_own_frames ? 1 : 0;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &own, sizeof(own)) != 0) {
    return fail();
  }
  // Ask the kernel to tell us how many frames it dropped for this socket (rx_kernel_drops).
  const int one = 1;
  if (::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one)) != 0) {
    return fail();
  }
  if (config.send_buffer_bytes > 0) {
    if (::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &config.send_buffer_bytes, sizeof(int)) != 0) {
      return fail();
    }
  }
  const unsigned int ifindex = ::if_nametoindex(config.interface.data());
  if (ifindex == 0U) {
    return fail();
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  // sockaddr_can -> sockaddr is the documented SocketCAN bind idiom.
  // NOLINTNEXTLINE(cppcoreguidelines-pro-type-reinterpret-cast)
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
    return fail();
  }
  fd_ = fd;
  clock_ = &clock;
  state_ = CanBusState::kActive;
  kernel_drops_seen_ = 0U;
  overflow_pending_ = false;
  last_errno_ = 0;
  return Status::kOk;
}

Status SocketCanBus::send(const CanFrame& frame, TimeNs deadline_ns) noexcept {
  if (!frame.valid()) {
    stats_.tx_rejected_invalid.increment();
    return Status::kInvalidArgument;
  }
  if (fd_ < 0) {
    return Status::kNotInitialised;
  }
  const Status st = tx_queue_.push(TxItem{frame, deadline_ns});
  if (st != Status::kOk) {
    stats_.tx_queue_full.increment();
  }
  return st;
}

Status SocketCanBus::flush(TimeNs now_ns) noexcept {
  if (fd_ < 0) {
    return Status::kNotInitialised;
  }
  stats_.tx_expired.add(static_cast<std::uint32_t>(tx_queue_.drop_expired(now_ns)));
  if (state_ == CanBusState::kBusOff) {
    return Status::kBusOff;
  }
  while (!tx_queue_.empty()) {
    const can_frame lf = to_linux(tx_queue_.front().frame);
    const ssize_t n = ::write(fd_, &lf, sizeof(lf));
    if (n == static_cast<ssize_t>(sizeof(lf))) {
      stats_.tx_frames.increment();
      tx_queue_.pop();
      note_link_up();
      continue;
    }
    const int err = (n < 0) ? errno : EIO;
    last_errno_ = err;
    if (err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS) {
      stats_.tx_deferred.increment();
      return Status::kWouldBlock;
    }
    if (is_link_down_errno(err)) {
      state_ = CanBusState::kDown;
      return Status::kIoError;
    }
    stats_.tx_io_errors.increment();
    tx_queue_.pop();
  }
  return Status::kOk;
}

Status SocketCanBus::receive(CanRxFrame& out) noexcept {
  if (fd_ < 0) {
    return Status::kNotInitialised;
  }
  for (;;) {
    can_frame lf{};
    iovec iov{&lf, sizeof(lf)};
    alignas(cmsghdr) std::array<std::uint8_t, CMSG_SPACE(sizeof(std::uint32_t))> control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EAGAIN || err == EWOULDBLOCK) {
        return Status::kWouldBlock;
      }
      if (err == EINTR) {
        continue;
      }
      last_errno_ = err;
      if (is_link_down_errno(err)) {
        state_ = CanBusState::kDown;
      } else {
        stats_.rx_io_errors.increment();
      }
      return Status::kIoError;
    }
    note_link_up();
    // Kernel drop count: cumulative per socket, delivered with each frame.
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0U;
        std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
        if (drops > kernel_drops_seen_) {
          stats_.rx_kernel_drops.add(drops - kernel_drops_seen_);
          overflow_pending_ = true;  // told with the next data frame returned
        }
        kernel_drops_seen_ = drops;
      }
    }
    if (n != static_cast<ssize_t>(sizeof(lf)) || lf.len > kCanMaxDlc) {
      stats_.rx_malformed.increment();
      continue;
    }
    std::array<std::uint8_t, kCanMaxDlc> data{};
    std::memcpy(data.data(), &lf.data[0], kCanMaxDlc);
    if ((lf.can_id & CAN_ERR_FLAG) != 0U) {
      handle_error_frame(lf.can_id & CAN_ERR_MASK, data);
      continue;
    }
    if ((lf.can_id & CAN_RTR_FLAG) != 0U) {
      // Remote frames are not part of either protocol; count them as malformed input.
      stats_.rx_malformed.increment();
      continue;
    }
    out.frame.extended = (lf.can_id & CAN_EFF_FLAG) != 0U;
    out.frame.id = out.frame.extended ? (lf.can_id & CAN_EFF_MASK) : (lf.can_id & CAN_SFF_MASK);
    out.frame.dlc = lf.len;
    out.frame.data = data;
    out.timestamp_ns = clock_->now_ns();
    out.after_overflow = overflow_pending_;
    overflow_pending_ = false;
    stats_.rx_frames.increment();
    return Status::kOk;
  }
}

void SocketCanBus::handle_error_frame(std::uint32_t err_class,
                                      const std::array<std::uint8_t, kCanMaxDlc>& data) noexcept {
  stats_.error_frames.increment();
  if ((err_class & CAN_ERR_TX_TIMEOUT) != 0U) {
    stats_.tx_timeouts.increment();
  }
  if ((err_class & CAN_ERR_ACK) != 0U) {
    stats_.ack_errors.increment();
  }
  if ((err_class & (CAN_ERR_PROT | CAN_ERR_BUSERROR)) != 0U) {
    stats_.protocol_violations.increment();
  }
  if ((err_class & CAN_ERR_CRTL) != 0U) {
    const std::uint8_t ctrl = data[1];
    if ((ctrl & CAN_ERR_CRTL_ACTIVE) != 0U) {
      if (state_ != CanBusState::kBusOff && state_ != CanBusState::kDown) {
        state_ = CanBusState::kActive;
      }
    } else {
      stats_.controller_problems.increment();
      if ((ctrl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0U) {
        state_ = CanBusState::kErrorPassive;
      } else if ((ctrl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0U &&
                 state_ == CanBusState::kActive) {
        state_ = CanBusState::kErrorWarning;
      }
    }
  }
  if ((err_class & CAN_ERR_BUSOFF) != 0U) {
    if (state_ != CanBusState::kBusOff) {
      stats_.bus_off_events.increment();
    }
    state_ = CanBusState::kBusOff;
  }
  if ((err_class & CAN_ERR_RESTARTED) != 0U) {
    stats_.restarts.increment();
    state_ = CanBusState::kActive;
  }
}

void SocketCanBus::note_link_up() noexcept {
  if (state_ == CanBusState::kDown) {
    state_ = CanBusState::kActive;
  }
}

}  // namespace dp::hal
