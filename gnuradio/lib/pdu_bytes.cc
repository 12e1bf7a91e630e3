#include "pdu_bytes.h"

namespace ncsmac::radio {

std::optional<std::span<const std::uint8_t>> pdu_bytes(const pmt::pmt_t& message) {
  if (!pmt::is_pair(message)) return std::nullopt;
  const pmt::pmt_t meta = pmt::car(message);
  const pmt::pmt_t data = pmt::cdr(message);
  if (!(pmt::is_null(meta) || pmt::is_dict(meta)) || !pmt::is_u8vector(data)) return std::nullopt;
  std::size_t length = 0;
  const std::uint8_t* bytes = pmt::u8vector_elements(data, length);
  return std::span<const std::uint8_t>(bytes, length);
}

pmt::pmt_t make_pdu(const pmt::pmt_t& key, const pmt::pmt_t& value,
                    const std::vector<std::uint8_t>& bytes) {
  const pmt::pmt_t meta = pmt::dict_add(pmt::make_dict(), key, value);
  return pmt::cons(meta, pmt::init_u8vector(bytes.size(), bytes.data()));
}

pmt::pmt_t stats_dict(const std::vector<StatsField>& fields) {
  pmt::pmt_t dict = pmt::make_dict();
  for (const StatsField& field : fields) {
    const pmt::pmt_t value = std::visit(
        [](auto v) -> pmt::pmt_t {
          using T = decltype(v);
          if constexpr (std::is_same_v<T, std::uint64_t>) {
            return pmt::from_uint64(v);
          } else if constexpr (std::is_same_v<T, std::int64_t>) {
            return pmt::from_long(v);
          } else {
            return pmt::from_double(v);
          }
        },
        field.value);
    dict = pmt::dict_add(dict, pmt::intern(field.name), value);
  }
  return dict;
}

}  // namespace ncsmac::radio
