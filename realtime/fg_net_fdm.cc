#include "realtime/fg_net_fdm.h"

#include <bit>
#include <cstring>

#include "engine/core/errors.h"

namespace quadsim {
namespace {

// Appends big-endian fields and checks each lands at the offset the table gives.
class BigEndianWriter {
 public:
  explicit BigEndianWriter(std::array<uint8_t, kFgNetFdmSize>* out) : out_(out) {}

  void u32(uint32_t v) {
    for (int i = 3; i >= 0; --i) (*out_)[pos_++] = static_cast<uint8_t>(v >> (8 * i));
  }
  void u64(uint64_t v) {
    for (int i = 7; i >= 0; --i) (*out_)[pos_++] = static_cast<uint8_t>(v >> (8 * i));
  }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void i32(int32_t v) { u32(std::bit_cast<uint32_t>(v)); }
  template <size_t N>
  void f32s(const std::array<float, N>& a) {
    for (float v : a) f32(v);
  }
  template <size_t N>
  void u32s(const std::array<uint32_t, N>& a) {
    for (uint32_t v : a) u32(v);
  }
  /// The layout check: the next field starts at `offset`.
  void at(size_t offset) const { QUADSIM_DEMAND(pos_ == offset); }

 private:
  std::array<uint8_t, kFgNetFdmSize>* out_;
  size_t pos_ = 0;
};

}  // namespace

std::array<uint8_t, kFgNetFdmSize> encodeFgNetFdm(const FgNetFdm& f) {
  static_assert(sizeof(float) == 4 && sizeof(double) == 8);
  std::array<uint8_t, kFgNetFdmSize> out{};
  BigEndianWriter w(&out);
  w.u32(kFgNetFdmVersion);
  w.u32(0);  // padding
  w.at(8);
  w.f64(f.longitude_rad);
  w.f64(f.latitude_rad);
  w.f64(f.altitude_m);
  w.at(32);
  w.f32(f.agl_m);
  w.f32(f.phi_rad);
  w.f32(f.theta_rad);
  w.f32(f.psi_rad);
  w.at(48);
  w.f32(f.alpha_rad);
  w.f32(f.beta_rad);
  w.f32(f.phidot_radps);
  w.f32(f.thetadot_radps);
  w.f32(f.psidot_radps);
  w.at(68);
  w.f32(f.vcas_kt);
  w.f32(f.climb_rate_ftps);
  w.f32(f.v_north_ftps);
  w.f32(f.v_east_ftps);
  w.f32(f.v_down_ftps);
  w.at(88);
  w.f32(f.v_body_u_ftps);
  w.f32(f.v_body_v_ftps);
  w.f32(f.v_body_w_ftps);
  w.at(100);
  w.f32(f.a_x_pilot_ftps2);
  w.f32(f.a_y_pilot_ftps2);
  w.f32(f.a_z_pilot_ftps2);
  w.at(112);
  w.f32(f.stall_warning);
  w.f32(f.slip_deg);
  w.at(120);
  w.u32(f.num_engines);
  w.u32s(f.eng_state);
  w.at(140);
  w.f32s(f.rpm);
  w.at(156);
  for (const auto* a : {&f.fuel_flow, &f.fuel_px, &f.egt, &f.cht, &f.mp_osi, &f.tit, &f.oil_temp, &f.oil_px})
    w.f32s(*a);
  w.at(284);
  w.u32(f.num_tanks);
  w.f32s(f.fuel_quantity);
  w.at(304);
  w.u32(f.num_wheels);
  w.u32s(f.wow);
  w.at(320);
  w.f32s(f.gear_pos);
  w.f32s(f.gear_steer);
  w.f32s(f.gear_compression);
  w.at(356);
  w.u32(f.cur_time);
  w.i32(f.warp);
  w.f32(f.visibility_m);
  w.at(368);
  for (float v : {f.elevator, f.elevator_trim_tab, f.left_flap, f.right_flap, f.left_aileron,
                  f.right_aileron, f.rudder, f.nose_wheel, f.speedbrake, f.spoilers})
    w.f32(v);
  w.at(kFgNetFdmSize);
  return out;
}

}  // namespace quadsim
