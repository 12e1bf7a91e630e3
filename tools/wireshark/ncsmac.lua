-- Wireshark dissector for ncsmac: the testbed air's capture header (LINKTYPE_USER0, the
-- files `ncsmac testbed --pcap` writes; docs/testbed.md, "Capture") and the MAC wire format,
-- version 1 (docs/wire-format.md): beacon, poll, data and ack frames with their CRC checked.
-- Load it with `wireshark -X lua_script:tools/wireshark/ncsmac.lua FILE.pcap` (README.md).

local air = Proto("ncsmac_air", "ncsmac testbed air capture")
local mac = Proto("ncsmac", "ncsmac MAC frame")

local outcomes = {
  [1] = "delivered", [2] = "partly_delivered", [3] = "collided", [4] = "link_loss",
  [5] = "half_duplex",
}
local frame_types = { [1] = "beacon", [2] = "poll", [3] = "data", [4] = "ack" }

local fa = {
  version = ProtoField.uint8("ncsmac_air.version", "Capture version"),
  outcome = ProtoField.uint8("ncsmac_air.outcome", "Outcome", base.DEC, outcomes),
  sender = ProtoField.uint16("ncsmac_air.sender", "Sender radio"),
  airtime = ProtoField.int64("ncsmac_air.airtime_ns", "Airtime (scenario ns)"),
  receiver_count = ProtoField.uint16("ncsmac_air.receiver_count", "Radios that decoded it"),
  receiver = ProtoField.uint16("ncsmac_air.receiver", "Decoded by radio"),
}
air.fields = { fa.version, fa.outcome, fa.sender, fa.airtime, fa.receiver_count, fa.receiver }

local fm = {
  version = ProtoField.uint8("ncsmac.version", "Version"),
  type = ProtoField.uint8("ncsmac.type", "Type", base.DEC, frame_types),
  seq = ProtoField.uint16("ncsmac.seq", "Sequence"),
  -- Addresses: 0 the gateway, i loop i's node, 0xFFFF broadcast.
  src = ProtoField.uint16("ncsmac.src", "Source"),
  dst = ProtoField.uint16("ncsmac.dst", "Destination"),
  payload_len = ProtoField.uint16("ncsmac.payload_len", "Payload length"),
  crc = ProtoField.uint16("ncsmac.crc", "CRC-16/KERMIT", base.HEX),
  crc_ok = ProtoField.bool("ncsmac.crc_ok", "CRC correct"),
  frame_length_slots = ProtoField.uint16("ncsmac.beacon.frame_length_slots", "Slots per frame"),
  slot_duration_us = ProtoField.uint32("ncsmac.beacon.slot_duration_us", "Slot duration (µs)"),
  slot_index = ProtoField.uint64("ncsmac.beacon.slot_index", "First slot index"),
  schedule_entries = ProtoField.uint16("ncsmac.beacon.schedule_entries", "Schedule entries"),
  schedule_loop = ProtoField.uint16("ncsmac.beacon.schedule_loop", "Slot's loop (0 unassigned)"),
  poll_loop = ProtoField.uint16("ncsmac.poll.loop", "Polled loop"),
  data_loop = ProtoField.uint16("ncsmac.data.loop", "Loop"),
  update_sequence = ProtoField.uint32("ncsmac.data.update_sequence", "Update sequence"),
  data_step = ProtoField.int64("ncsmac.data.generation_step", "Generation step (nu)"),
  state_entries = ProtoField.uint8("ncsmac.data.state_entries", "State entries"),
  state = ProtoField.double("ncsmac.data.state", "State entry"),
  ack_loop = ProtoField.uint16("ncsmac.ack.loop", "Loop"),
  acked_sequence = ProtoField.uint32("ncsmac.ack.acked_update_sequence", "Acked update sequence"),
  ack_step = ProtoField.int64("ncsmac.ack.generation_step", "Generation step (nu)"),
}
mac.fields = {
  fm.version, fm.type, fm.seq, fm.src, fm.dst, fm.payload_len, fm.crc, fm.crc_ok,
  fm.frame_length_slots, fm.slot_duration_us, fm.slot_index, fm.schedule_entries,
  fm.schedule_loop, fm.poll_loop, fm.data_loop, fm.update_sequence, fm.data_step,
  fm.state_entries, fm.state, fm.ack_loop, fm.acked_sequence, fm.ack_step,
}

local e_malformed = ProtoExpert.new("ncsmac.malformed", "Malformed ncsmac frame",
                                    expert.group.MALFORMED, expert.severity.ERROR)
local e_bad_crc = ProtoExpert.new("ncsmac.bad_crc", "CRC mismatch", expert.group.CHECKSUM,
                                  expert.severity.ERROR)
mac.experts = { e_malformed, e_bad_crc }

local bits = bit32 or bit

-- CRC-16/KERMIT (reflected polynomial 0x8408, init 0, no final xor) over tvb bytes [0, n).
local function crc16_kermit(tvb, n)
  local crc = 0
  for k = 0, n - 1 do
    crc = bits.bxor(crc, tvb(k, 1):uint())
    for _ = 1, 8 do
      if bits.band(crc, 1) == 1 then
        crc = bits.bxor(bits.rshift(crc, 1), 0x8408)
      else
        crc = bits.rshift(crc, 1)
      end
    end
  end
  return crc
end

local payloads = {}

payloads[1] = function(tvb, tree, p, len)  -- beacon, 16 + 2 S bytes
  if len < 16 then return false end
  tree:add_le(fm.frame_length_slots, tvb(p, 2))
  tree:add_le(fm.slot_duration_us, tvb(p + 2, 4))
  tree:add_le(fm.slot_index, tvb(p + 6, 8))
  tree:add_le(fm.schedule_entries, tvb(p + 14, 2))
  local entries = tvb(p + 14, 2):le_uint()
  if len ~= 16 + 2 * entries then return false end
  for k = 0, entries - 1 do tree:add_le(fm.schedule_loop, tvb(p + 16 + 2 * k, 2)) end
  return true, string.format("beacon slot %s, %d slots", tvb(p + 6, 8):le_uint64(),
                             tvb(p, 2):le_uint())
end

payloads[2] = function(tvb, tree, p, len)  -- poll, 2 bytes
  if len ~= 2 then return false end
  tree:add_le(fm.poll_loop, tvb(p, 2))
  return true, string.format("poll loop %d", tvb(p, 2):le_uint())
end

payloads[3] = function(tvb, tree, p, len)  -- data, 15 + 8 n bytes
  if len < 15 then return false end
  tree:add_le(fm.data_loop, tvb(p, 2))
  tree:add_le(fm.update_sequence, tvb(p + 2, 4))
  tree:add_le(fm.data_step, tvb(p + 6, 8))
  tree:add_le(fm.state_entries, tvb(p + 14, 1))
  local n = tvb(p + 14, 1):uint()
  if len ~= 15 + 8 * n then return false end
  for k = 0, n - 1 do tree:add_le(fm.state, tvb(p + 15 + 8 * k, 8)) end
  return true, string.format("data loop %d nu %s", tvb(p, 2):le_uint(), tvb(p + 6, 8):le_int64())
end

payloads[4] = function(tvb, tree, p, len)  -- ack, 14 bytes
  if len ~= 14 then return false end
  tree:add_le(fm.ack_loop, tvb(p, 2))
  tree:add_le(fm.acked_sequence, tvb(p + 2, 4))
  tree:add_le(fm.ack_step, tvb(p + 6, 8))
  return true, string.format("ack loop %d nu %s", tvb(p, 2):le_uint(), tvb(p + 6, 8):le_int64())
end

function mac.dissector(tvb, pinfo, root)
  pinfo.cols.protocol = "ncsmac"
  local size = tvb:len()
  local tree = root:add(mac, tvb())
  if size < 12 then
    tree:add_proto_expert_info(e_malformed, "shorter than header and CRC (12 bytes)")
    return size
  end
  tree:add(fm.version, tvb(0, 1))
  tree:add(fm.type, tvb(1, 1))
  tree:add_le(fm.seq, tvb(2, 2))
  tree:add_le(fm.src, tvb(4, 2))
  tree:add_le(fm.dst, tvb(6, 2))
  tree:add_le(fm.payload_len, tvb(8, 2))
  local len = tvb(8, 2):le_uint()
  if tvb(0, 1):uint() ~= 1 or size ~= 12 + len then
    tree:add_proto_expert_info(e_malformed, "not version 1, or length does not match")
    return size
  end
  local crc = tvb(10 + len, 2):le_uint()
  local crc_item = tree:add_le(fm.crc, tvb(10 + len, 2))
  local crc_ok = crc16_kermit(tvb, 10 + len) == crc
  tree:add(fm.crc_ok, crc_ok):set_generated()
  if not crc_ok then crc_item:add_proto_expert_info(e_bad_crc) end
  local parse = payloads[tvb(1, 1):uint()]
  local ok, text = false, nil
  if parse then ok, text = parse(tvb, tree, 10, len) end
  if not ok then
    tree:add_proto_expert_info(e_malformed, "unknown type or payload length")
    return size
  end
  tree:append_text(": " .. text)
  pinfo.cols.info:set(string.format("%s (%d -> %s, seq %d)", text, tvb(4, 2):le_uint(),
                                    tvb(6, 2):le_uint() == 0xFFFF and "all" or tvb(6, 2):le_uint(),
                                    tvb(2, 2):le_uint()))
  return size
end

function air.dissector(tvb, pinfo, root)
  pinfo.cols.protocol = "ncsmac-air"
  local tree = root:add(air, tvb())
  if tvb:len() < 14 or tvb(0, 1):uint() ~= 1 then return 0 end
  tree:add(fa.version, tvb(0, 1))
  tree:add(fa.outcome, tvb(1, 1))
  tree:add_le(fa.sender, tvb(2, 2))
  tree:add_le(fa.airtime, tvb(4, 8))
  tree:add_le(fa.receiver_count, tvb(12, 2))
  local receivers = tvb(12, 2):le_uint()
  local header = 14 + 2 * receivers
  if tvb:len() < header then return 0 end
  for k = 0, receivers - 1 do tree:add_le(fa.receiver, tvb(14 + 2 * k, 2)) end
  tree:set_len(header)
  tree:append_text(string.format(": %s, from radio %d",
                                 outcomes[tvb(1, 1):uint()] or "?", tvb(2, 2):le_uint()))
  mac.dissector(tvb(header):tvb(), pinfo, root)
  pinfo.cols.info:prepend((outcomes[tvb(1, 1):uint()] or "?") .. ": ")
  return tvb:len()
end

local user0 = (wtap_encaps and wtap_encaps.USER0) or wtap.USER0
DissectorTable.get("wtap_encap"):add(user0, air)
