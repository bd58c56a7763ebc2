//! The framer (`imc::framer::Framer`) over any bytes: the first byte picks a
//! chunk size, the rest is a stream, framed as it is and with a good packet
//! (made of the input's last bytes) spliced into its middle. Nothing panics,
//! and: the events tile the stream in order; each packet is the stream's
//! bytes, starts with the sync number, is as long as its size field says and
//! has a good CRC; the framer never holds more than one 65535-byte packet;
//! feeding in chunks gives the events of feeding the whole stream at once; and
//! the spliced packet is reported at its offset, unless a packet reported over
//! it (a false candidate whose CRC matched) took its bytes.

#![no_main]

use imc::framer::{Event, Framer};
use imc::{crc16, MAX_PACKET_SIZE, SYNC};
use libfuzzer_sys::fuzz_target;

fn frame(stream: &[u8], chunk: usize) -> Vec<Event> {
    let mut framer = Framer::new();
    let mut out = Vec::new();
    for part in stream.chunks(chunk.max(1)) {
        framer.feed(part, &mut out);
        assert!(
            framer.buffered() <= MAX_PACKET_SIZE,
            "holds more than one packet"
        );
    }
    framer.finish(&mut out);
    out
}

fn check(stream: &[u8], chunk: usize) -> Vec<Event> {
    let events = frame(stream, chunk);
    let mut at = 0u64;
    for e in &events {
        assert_eq!(e.offset(), at, "the events do not tile the stream");
        if let Event::Packet { offset, data } = e {
            let o = *offset as usize;
            assert_eq!(
                &stream[o..o + data.len()],
                &data[..],
                "a packet is not the stream's bytes"
            );
            let little = match data[..2] {
                [a, b] if [a, b] == SYNC.to_le_bytes() => true,
                [a, b] if [a, b] == SYNC.to_be_bytes() => false,
                _ => panic!("a packet's sync"),
            };
            let u16_at = |k: usize| {
                let b = [data[k], data[k + 1]];
                if little {
                    u16::from_le_bytes(b)
                } else {
                    u16::from_be_bytes(b)
                }
            };
            let size = usize::from(u16_at(4));
            assert_eq!(
                data.len(),
                size + 22,
                "a packet's length is not its size field's"
            );
            assert_eq!(
                crc16(&data[..20 + size]),
                u16_at(20 + size),
                "a packet with a bad CRC"
            );
        }
        at += e.length();
    }
    assert_eq!(
        at,
        stream.len() as u64,
        "the events do not cover the stream"
    );
    assert_eq!(
        frame(stream, stream.len()),
        events,
        "chunking changes the events"
    );
    events
}

fuzz_target!(|data: &[u8]| {
    let Some((&first, stream)) = data.split_first() else {
        return;
    };
    let chunk = 1 + usize::from(first % 64);
    check(stream, chunk);

    let n = stream.len().min(40);
    let little = first & 0x80 == 0;
    let u16b = |v: u16| {
        if little {
            v.to_le_bytes()
        } else {
            v.to_be_bytes()
        }
    };
    let mut packet = Vec::new();
    packet.extend_from_slice(&u16b(SYNC));
    packet.extend_from_slice(&[0, 0]);
    packet.extend_from_slice(&u16b(n as u16));
    packet.extend_from_slice(&[0; 14]);
    packet.extend_from_slice(&stream[stream.len() - n..]);
    let crc = crc16(&packet);
    packet.extend_from_slice(&u16b(crc));
    let half = stream.len() / 2;
    let at = half as u64;
    let spliced = [&stream[..half], &packet[..], &stream[half..]].concat();
    let events = check(&spliced, chunk);
    let end = at + packet.len() as u64;
    let kept = events.iter().any(|e| match e {
        Event::Packet { offset, data } => {
            (*offset == at && *data == packet)
                || (*offset != at && *offset < end && at < *offset + data.len() as u64)
        }
        Event::Skipped { .. } => false,
    });
    assert!(kept, "the spliced packet was lost");
});
