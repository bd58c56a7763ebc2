-- The dissector: hand-written, the same for every spec; it reads SPEC, E and M above.

local HEADER_SIZE = 20
local FOOTER_SIZE = 2
local MAX_PACKET_SIZE = 65535
local NULL_ID = 0xFFFF
local MAX_DEPTH = 32
-- Wireshark's port type of TCP (pinfo.port_type)
local PT_TCP = 2
local SYNC = SPEC.sync
local SYNC_SWAPPED = bit32.bor(bit32.rshift(SYNC, 8), bit32.lshift(bit32.band(SYNC, 0xFF), 8))

local imc = Proto("imc", "IMC " .. SPEC.version .. " (Inter-Module Communication)")

-- Message names by id, for the message id, inline ids and list elements.
local message_names = { [NULL_ID] = "null" }
for id, m in pairs(M) do
    message_names[id] = m.abbrev
end

local hf = {
    sync = ProtoField.uint16("imc.sync", "Synchronization number", base.HEX, nil, nil,
        "the spec's sync number; read byte-swapped, the packet is big-endian"),
    byte_order = ProtoField.string("imc.byte_order", "Byte order", base.ASCII,
        "the order of every multi-byte value, as the sync number tells it"),
    mgid = ProtoField.uint16("imc.mgid", "Message id", base.DEC, message_names),
    size = ProtoField.uint16("imc.size", "Payload size", base.DEC, nil, nil, "payload bytes"),
    timestamp = ProtoField.double("imc.timestamp", "Timestamp", "seconds since the epoch"),
    time = ProtoField.absolute_time("imc.time", "Time", base.UTC, "the timestamp as a time"),
    src = ProtoField.uint16("imc.src", "Source", base.HEX_DEC, nil, nil, "source address"),
    src_ent = ProtoField.uint8("imc.src_ent", "Source entity", base.DEC),
    dst = ProtoField.uint16("imc.dst", "Destination", base.HEX_DEC, nil, nil,
        "destination address"),
    dst_ent = ProtoField.uint8("imc.dst_ent", "Destination entity", base.DEC),
    abbrev = ProtoField.string("imc.abbrev", "Message", base.ASCII, "the message's abbrev"),
    payload = ProtoField.bytes("imc.payload", "Payload", base.NONE,
        "the payload of a message this spec does not have"),
    extra = ProtoField.bytes("imc.extra", "Extra", base.NONE,
        "payload bytes after the last field (a newer spec's fields?)"),
    crc = ProtoField.uint16("imc.crc", "CRC-16", base.HEX, nil, nil,
        "CRC-16/ARC of the header and payload"),
    crc_good = ProtoField.bool("imc.crc.good", "CRC good"),
    element = ProtoField.uint16("imc.element", "Element", base.DEC, message_names, nil,
        "an element of a message-list: its message id"),
    skipped = ProtoField.bytes("imc.skipped", "Skipped bytes", base.NONE,
        "bytes of a TCP stream that are no IMC packet"),
}

local ef = {
    bad_sync = ProtoExpert.new("imc.expert.bad_sync", "Not the spec's sync number",
        expert.group.MALFORMED, expert.severity.ERROR),
    truncated = ProtoExpert.new("imc.expert.truncated", "Packet cut short",
        expert.group.MALFORMED, expert.severity.ERROR),
    bad_crc = ProtoExpert.new("imc.expert.bad_crc", "Bad CRC",
        expert.group.CHECKSUM, expert.severity.ERROR),
    unknown_message = ProtoExpert.new("imc.expert.unknown_message", "Unknown message id",
        expert.group.UNDECODED, expert.severity.WARN),
    bad_payload = ProtoExpert.new("imc.expert.bad_payload", "Payload runs short",
        expert.group.MALFORMED, expert.severity.ERROR),
    bad_inline = ProtoExpert.new("imc.expert.bad_inline", "Inline message not allowed here",
        expert.group.MALFORMED, expert.severity.ERROR),
    too_deep = ProtoExpert.new("imc.expert.too_deep", "Inline messages nested too deep",
        expert.group.MALFORMED, expert.severity.ERROR),
    extra = ProtoExpert.new("imc.expert.extra", "Leftover payload bytes",
        expert.group.PROTOCOL, expert.severity.NOTE),
    deprecated = ProtoExpert.new("imc.expert.deprecated", "Deprecated message",
        expert.group.DEPRECATED, expert.severity.NOTE),
    skipped = ProtoExpert.new("imc.expert.skipped", "Bytes skipped to the next sync number",
        expert.group.MALFORMED, expert.severity.WARN),
}

-- Wire types: size and ProtoField constructor.
local INTEGERS = {
    int8_t = { 1, ProtoField.int8 },
    uint8_t = { 1, ProtoField.uint8 },
    int16_t = { 2, ProtoField.int16 },
    uint16_t = { 2, ProtoField.uint16 },
    int32_t = { 4, ProtoField.int32 },
    uint32_t = { 4, ProtoField.uint32 },
    int64_t = { 8, ProtoField.int64 },
}
local FLOATS = { fp32_t = 4, fp64_t = 8 }

-- Every field's ProtoField (and its bits' ones), made from the tables.
local fields = {}
for _, f in pairs(hf) do
    fields[#fields + 1] = f
end
for _, m in pairs(M) do
    m.pf = ProtoField.none(m.filter, m.abbrev, m.desc)
    fields[#fields + 1] = m.pf
    for _, f in ipairs(m.fields) do
        local int = INTEGERS[f.wire]
        if int then
            local display = base.DEC
            if f.shape == "bitfield" then
                display = base.HEX
            end
            -- a bitfield's names are its bits' (below); Wireshark names no 64-bit values
            local values = f.values
            if f.shape == "bitfield" or f.wire == "int64_t" then
                values = nil
            end
            f.size = int[1]
            f.pf = int[2](f.filter, f.name, display, values, nil, f.desc)
            if f.bits then
                f.bit_pfs = {}
                for i, b in ipairs(f.bits) do
                    f.bit_pfs[i] = ProtoField.bool(b[1], b[2], 8 * f.size, nil, b[3])
                    fields[#fields + 1] = f.bit_pfs[i]
                end
            end
        elseif FLOATS[f.wire] then
            f.size = FLOATS[f.wire]
            f.pf = ProtoField.double(f.filter, f.name, f.desc)
        elseif f.wire == "plaintext" then
            f.pf = ProtoField.string(f.filter, f.name, base.UNICODE, f.desc)
        elseif f.wire == "rawdata" then
            f.pf = ProtoField.bytes(f.filter, f.name, base.NONE, f.desc)
        elseif f.wire == "message" then
            f.pf = ProtoField.uint16(f.filter, f.name, base.DEC, message_names, nil, f.desc)
        else
            f.pf = ProtoField.uint16(f.filter, f.name, base.DEC, nil, nil, f.desc)
        end
        fields[#fields + 1] = f.pf
    end
end
imc.fields = fields
imc.experts = ef

-- CRC-16/ARC: polynomial 0x8005 reflected (0xA001), initial value 0, no final xor.
local CRC_TABLE = {}
for i = 0, 255 do
    local crc = i
    for _ = 1, 8 do
        if bit32.band(crc, 1) ~= 0 then
            crc = bit32.bxor(bit32.rshift(crc, 1), 0xA001)
        else
            crc = bit32.rshift(crc, 1)
        end
    end
    CRC_TABLE[i] = crc
end

local function crc16(bytes)
    local crc = 0
    for i = 0, bytes:len() - 1 do
        local index = bit32.band(bit32.bxor(crc, bytes:get_index(i)), 0xFF)
        crc = bit32.bxor(bit32.rshift(crc, 8), CRC_TABLE[index])
    end
    return crc
end

-- Reading in the packet's byte order.
local function uint(range, le)
    if le then
        return range:le_uint()
    end
    return range:uint()
end

local function add(tree, pf, range, le)
    if le then
        return tree:add_le(pf, range)
    end
    return tree:add(pf, range)
end

-- A float as canonical JSON writes it: the shortest text that reads back to it.
local function float_text(x)
    if x ~= x then
        return "NaN"
    elseif x == math.huge then
        return "Infinity"
    elseif x == -math.huge then
        return "-Infinity"
    elseif x == 0 and 1 / x < 0 then
        return "-0.0"
    end
    for digits = 15, 17 do
        local text = string.format("%." .. digits .. "g", x)
        if tonumber(text) == x then
            return text
        end
    end
    return string.format("%.17g", x)
end

-- A failure of the payload: the expert info on `item`, and no offset (nil).
local function fail(item, expert_field, text)
    item:add_proto_expert_info(expert_field, text)
    return nil
end

local dissect_fields

-- One inline message (an inline field's or a list element's): its id as `pf`, then
-- its fields under it. Returns the offset after it, or nil after an expert info.
local function dissect_inline(tvb, tree, pf, allowed, offset, stop, le, depth, what)
    if offset + 2 > stop then
        return fail(tree, ef.bad_payload, what .. ": its 2-byte id runs past the payload")
    end
    local range = tvb(offset, 2)
    local id = uint(range, le)
    local item = add(tree, pf, range, le)
    if id == NULL_ID then
        return offset + 2
    end
    local m = M[id]
    if m == nil then
        return fail(item, ef.bad_inline, what .. ": inline id " .. id .. " is not in the spec")
    end
    if allowed and not allowed[id] then
        return fail(item, ef.bad_inline, what .. ": " .. m.abbrev .. " is not allowed here")
    end
    if depth + 1 > MAX_DEPTH then
        return fail(item, ef.too_deep, what .. ": nesting deeper than " .. MAX_DEPTH)
    end
    local after = dissect_fields(tvb, item, m, offset + 2, stop, le, depth + 1)
    if after then
        item:set_len(after - offset)
    end
    return after
end

-- One field at `offset`; returns the offset after it, or nil after an expert info.
local function dissect_field(tvb, tree, m, f, offset, stop, le, depth)
    local what = m.abbrev .. "." .. f.abbrev
    if f.size then
        if offset + f.size > stop then
            return fail(tree, ef.bad_payload, what .. " runs past the payload")
        end
        local range = tvb(offset, f.size)
        local item
        if FLOATS[f.wire] then
            local x
            if le then
                x = range:le_float()
            else
                x = range:float()
            end
            local label = f.name .. ": " .. float_text(x)
            if f.unit then
                label = label .. " " .. f.unit
            end
            item = tree:add(f.pf, range, x, label)
        else
            item = add(tree, f.pf, range, le)
            if f.unit then
                item:append_text(" " .. f.unit)
            end
            if f.bit_pfs then
                local value = uint(range, le)
                local set = {}
                for i, pf in ipairs(f.bit_pfs) do
                    add(item, pf, range, le)
                    local mask = f.bits[i][3]
                    if bit32.band(value, mask) == mask then
                        set[#set + 1] = f.bits[i][2]
                    end
                end
                if #set > 0 then
                    item:append_text(" (" .. table.concat(set, " | ") .. ")")
                end
            end
        end
        return offset + f.size
    end
    if offset + 2 > stop then
        return fail(tree, ef.bad_payload, what .. ": its 2-byte prefix runs past the payload")
    end
    local prefix = tvb(offset, 2)
    local n = uint(prefix, le)
    if f.wire == "plaintext" or f.wire == "rawdata" then
        if offset + 2 + n > stop then
            return fail(tree, ef.bad_payload, what .. ": " .. n .. " bytes run past the payload")
        end
        local range = tvb(offset + 2, n)
        local item
        if f.wire == "plaintext" then
            item = tree:add_packet_field(f.pf, range, ENC_ISO_8859_1)
        else
            item = tree:add(f.pf, range)
        end
        item:append_text(" (" .. n .. " bytes)")
        return offset + 2 + n
    end
    if f.wire == "message" then
        return dissect_inline(tvb, tree, f.pf, f.allowed, offset, stop, le, depth, what)
    end
    -- a message-list: its count, then each element as an inline message
    local item = add(tree, f.pf, prefix, le)
    item:append_text(" elements")
    offset = offset + 2
    if 2 * n > stop - offset then
        return fail(item, ef.bad_payload,
            what .. ": " .. n .. " elements cannot fit in the " .. (stop - offset) .. " bytes left")
    end
    for i = 1, n do
        offset = dissect_inline(tvb, item, hf.element, f.allowed, offset, stop, le, depth,
            what .. "[" .. (i - 1) .. "]")
        if not offset then
            return nil
        end
    end
    item:set_len(offset - prefix:offset())
    return offset
end

dissect_fields = function(tvb, tree, m, offset, stop, le, depth)
    for _, f in ipairs(m.fields) do
        offset = dissect_field(tvb, tree, m, f, offset, stop, le, depth)
        if not offset then
            return nil
        end
    end
    return offset
end

-- The byte order a packet's first two bytes say (true: little-endian), or nil.
local function byte_order(tvb, offset)
    local sync = tvb(offset, 2):le_uint()
    if sync == SYNC then
        return true
    elseif sync == SYNC_SWAPPED then
        return false
    end
    return nil
end

-- One packet at `offset` (its sync checked, its bytes all there): its tree, the
-- Info column. Returns its length.
local function dissect_packet(tvb, pinfo, tree, offset, le)
    local size = uint(tvb(offset + 4, 2), le)
    local total = HEADER_SIZE + size + FOOTER_SIZE
    local root = tree:add(imc, tvb(offset, total))
    local sync_item = add(root, hf.sync, tvb(offset, 2), le)
    local order = "big-endian"
    if le then
        order = "little-endian"
    end
    root:add(hf.byte_order, tvb(offset, 2), order):set_generated()
    sync_item:append_text(" (" .. order .. ")")
    local mgid = uint(tvb(offset + 2, 2), le)
    add(root, hf.mgid, tvb(offset + 2, 2), le)
    add(root, hf.size, tvb(offset + 4, 2), le)
    local stamp = tvb(offset + 6, 8)
    local t
    if le then
        t = stamp:le_float()
    else
        t = stamp:float()
    end
    local stamp_item = root:add(hf.timestamp, stamp, t, "Timestamp: " .. float_text(t) .. " s")
    if t >= 0 and t < 2 ^ 53 then
        local secs = math.floor(t)
        local nsecs = math.floor((t - secs) * 1e9 + 0.5)
        if nsecs >= 1000000000 then
            secs, nsecs = secs + 1, 0
        end
        stamp_item:add(hf.time, stamp, NSTime.new(secs, nsecs)):set_generated()
    end
    local src = uint(tvb(offset + 14, 2), le)
    local dst = uint(tvb(offset + 17, 2), le)
    add(root, hf.src, tvb(offset + 14, 2), le)
    add(root, hf.src_ent, tvb(offset + 16, 1), le)
    add(root, hf.dst, tvb(offset + 17, 2), le)
    add(root, hf.dst_ent, tvb(offset + 19, 1), le)

    local m = M[mgid]
    local name = m and m.abbrev or ("unknown message " .. mgid)
    root:append_text(", " .. name)
    local start = offset + HEADER_SIZE
    local stop = start + size
    local info = name
    if m == nil then
        local item = root:add(hf.payload, tvb(start, size))
        item:add_proto_expert_info(ef.unknown_message,
            "Message id " .. mgid .. " is not in " .. SPEC.name .. " " .. SPEC.version)
    else
        root:add(hf.abbrev, tvb(offset + 2, 2), m.abbrev):set_generated()
        local label = m.abbrev .. " (" .. mgid .. "): " .. m.name
        if m.deprecated then
            label = label .. " [deprecated]"
        end
        local node = root:add(m.pf, tvb(start, size))
        node:set_text(label)
        if m.deprecated then
            node:add_proto_expert_info(ef.deprecated, m.abbrev .. " is deprecated")
            info = info .. " [deprecated]"
        end
        local after = dissect_fields(tvb, node, m, start, stop, le, 1)
        if after and after < stop then
            local item = root:add(hf.extra, tvb(after, stop - after))
            item:add_proto_expert_info(ef.extra,
                (stop - after) .. " bytes after the last field of " .. m.abbrev)
        end
    end
    local want = crc16(tvb(offset, HEADER_SIZE + size):bytes())
    local crc_range = tvb(stop, FOOTER_SIZE)
    local got = uint(crc_range, le)
    local crc_item = add(root, hf.crc, crc_range, le)
    if want == got then
        crc_item:append_text(" [correct]")
        root:add(hf.crc_good, crc_range, true):set_generated()
    else
        crc_item:append_text(string.format(" [incorrect, should be 0x%04x]", want))
        root:add(hf.crc_good, crc_range, false):set_generated()
        crc_item:add_proto_expert_info(ef.bad_crc,
            string.format("Bad CRC: 0x%04x, the bytes give 0x%04x", got, want))
    end

    if want ~= got then
        info = info .. " [bad CRC]"
    end
    pinfo.cols.info:append(string.format("%s 0x%04x -> 0x%04x", info, src, dst))
    return total
end

-- The Info column: the packets of a frame, a comma between them (TCP may call the
-- dissector more than once for one frame: the protocol column says IMC by then).
local function set_columns(pinfo)
    if tostring(pinfo.cols.protocol) == "IMC" then
        pinfo.cols.info:append(", ")
    else
        pinfo.cols.protocol = "IMC"
        pinfo.cols.info:clear()
    end
end

-- A datagram (UDP): one packet at its start.
local function dissect_datagram(tvb, pinfo, tree)
    local len = tvb:len()
    set_columns(pinfo)
    if len < 2 then
        local item = tree:add(imc, tvb())
        item:add_proto_expert_info(ef.truncated, len .. " bytes, shorter than the sync number")
        return len
    end
    local le = byte_order(tvb, 0)
    if le == nil then
        local item = tree:add(imc, tvb())
        item:add_proto_expert_info(ef.bad_sync, string.format(
            "Sync 0x%s, the spec's is 0x%04X in either order", tostring(tvb(0, 2):bytes()), SYNC))
        pinfo.cols.info:append("not IMC (bad sync)")
        return len
    end
    if len < HEADER_SIZE then
        local item = tree:add(imc, tvb())
        item:add_proto_expert_info(ef.truncated,
            len .. " bytes, shorter than the " .. HEADER_SIZE .. "-byte header")
        pinfo.cols.info:append("truncated")
        return len
    end
    local size = uint(tvb(4, 2), le)
    local total = HEADER_SIZE + size + FOOTER_SIZE
    if total > len then
        local item = tree:add(imc, tvb())
        add(item, hf.sync, tvb(0, 2), le)
        add(item, hf.mgid, tvb(2, 2), le)
        add(item, hf.size, tvb(4, 2), le)
        item:add_proto_expert_info(ef.truncated,
            len .. " bytes, the header says " .. total)
        pinfo.cols.info:append("truncated")
        return len
    end
    dissect_packet(tvb, pinfo, tree, 0, le)
    if total < len then
        local item = tree:add(hf.skipped, tvb(total, len - total))
        item:add_proto_expert_info(ef.skipped, (len - total) .. " bytes after the packet")
    end
    return len
end

-- A TCP stream: packets one after another, found as the framer finds them (a sync
-- number in either order; a candidate whose CRC fails is skipped one byte on), their
-- bytes reassembled across segments.
local tcp_len = Field.new("tcp.len")

-- The packets and skipped byte ranges of a stream's bytes, and where more bytes are
-- needed (offset, how many), if anywhere.
local function scan_stream(tvb)
    local len = tvb:len()
    local events = {}
    local offset = 0
    local skip_from = nil
    local function flush(upto)
        if skip_from and upto > skip_from then
            events[#events + 1] = { "skipped", skip_from, upto - skip_from }
        end
        skip_from = nil
    end
    while offset < len do
        local le = nil
        if len - offset >= 2 then
            le = byte_order(tvb, offset)
        end
        if len - offset < 2 or (le ~= nil and len - offset < HEADER_SIZE) then
            flush(offset)
            return events, offset, DESEGMENT_ONE_MORE_SEGMENT
        end
        if le == nil then
            skip_from = skip_from or offset
            offset = offset + 1
        else
            local size = uint(tvb(offset + 4, 2), le)
            local total = HEADER_SIZE + size + FOOTER_SIZE
            if total > MAX_PACKET_SIZE then
                skip_from = skip_from or offset
                offset = offset + 1
            elseif len - offset < total then
                flush(offset)
                return events, offset, total - (len - offset)
            elseif crc16(tvb(offset, HEADER_SIZE + size):bytes())
                ~= uint(tvb(offset + HEADER_SIZE + size, 2), le) then
                skip_from = skip_from or offset
                offset = offset + 1
            else
                flush(offset)
                events[#events + 1] = { "packet", offset, total, le }
                offset = offset + total
            end
        end
    end
    flush(len)
    return events, nil, nil
end

local function dissect_stream(tvb, pinfo, tree)
    local events, need_at, need = scan_stream(tvb)
    if need_at then
        pinfo.desegment_offset = need_at
        pinfo.desegment_len = need
        -- More needed from an offset inside an earlier segment's bytes: TCP does not
        -- split what it reassembled, so these bytes come again, from their start,
        -- once the rest is there: show them then, once.
        local segment = tcp_len()
        if need_at > 0 and segment and need_at < tvb:len() - segment.value then
            return tvb:len()
        end
    end
    for _, e in ipairs(events) do
        if e[1] == "packet" then
            set_columns(pinfo)
            dissect_packet(tvb, pinfo, tree, e[2], e[4])
        else
            local item = tree:add(hf.skipped, tvb(e[2], e[3]))
            item:add_proto_expert_info(ef.skipped, e[3] .. " bytes skipped")
        end
    end
    return tvb:len()
end

function imc.dissector(tvb, pinfo, tree)
    if pinfo.port_type == PT_TCP then
        return dissect_stream(tvb, pinfo, tree)
    end
    return dissect_datagram(tvb, pinfo, tree)
end

-- A UDP datagram on another port is IMC when it starts with the sync number and
-- holds the packet its header announces.
local function heuristic(tvb, pinfo, tree)
    local len = tvb:len()
    if len < HEADER_SIZE + FOOTER_SIZE then
        return false
    end
    local le = byte_order(tvb, 0)
    if le == nil then
        return false
    end
    local size = uint(tvb(4, 2), le)
    if HEADER_SIZE + size + FOOTER_SIZE > len then
        return false
    end
    dissect_datagram(tvb, pinfo, tree)
    return true
end

-- Ports: DUNE's and Neptus's UDP ports (6001 to 6009, 6002 DUNE's default), the
-- discovery (multicast) ports 30100 to 30104, DUNE's TCP server on 7001; more in
-- Edit > Preferences > Protocols > IMC.
local DEFAULT_UDP = "6001-6009,30100-30104"
local DEFAULT_TCP = "7001"
imc.prefs.udp_ports = Pref.range("UDP ports", DEFAULT_UDP,
    "UDP ports of IMC (DUNE's default is 6002; 30100-30104 are the discovery ports)", 65535)
imc.prefs.tcp_ports = Pref.range("TCP ports", DEFAULT_TCP,
    "TCP ports of IMC streams (DUNE's TCP server listens on 7001)", 65535)

local udp_table = DissectorTable.get("udp.port")
local tcp_table = DissectorTable.get("tcp.port")
local udp_ports = DEFAULT_UDP
local tcp_ports = DEFAULT_TCP
udp_table:add(udp_ports, imc)
tcp_table:add(tcp_ports, imc)

function imc.prefs_changed()
    if udp_ports ~= imc.prefs.udp_ports then
        udp_table:remove(udp_ports, imc)
        udp_ports = imc.prefs.udp_ports
        udp_table:add(udp_ports, imc)
    end
    if tcp_ports ~= imc.prefs.tcp_ports then
        tcp_table:remove(tcp_ports, imc)
        tcp_ports = imc.prefs.tcp_ports
        tcp_table:add(tcp_ports, imc)
    end
end

imc:register_heuristic("udp", heuristic)
