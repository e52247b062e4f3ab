//! The servo end of Dynamixel protocol 2.0, and the XL330's control table.
//!
//! This is the side of the wire that the servos speak: it parses instruction packets from
//! a byte stream (header `FF FF FD 00`, id, length, instruction, byte-stuffed parameters,
//! CRC-16 [`crate::crc::dynamixel`]), answers with status packets (instruction `0x55`) and
//! keeps each servo's control table. It is written from the protocol's specification,
//! independently of the host side (which is the `rustypot` crate, see [`crate::bus`]), so
//! that a test through it checks the host's protocol code packet by packet.
//!
//! Instructions served: ping (`0x01`), read (`0x02`), write (`0x03`), reboot (`0x08`), sync
//! read (`0x82`), sync write (`0x83`). A packet with a bad CRC, a bad length or from a
//! truncated stream is dropped and counted ([`ParseErrors`]); the parser resynchronises on
//! the next header. A real servo answers a unicast packet whose CRC fails with a CRC-error
//! status; this end stays silent instead (the id of a corrupted packet cannot be trusted).

/// The packet header.
pub const HEADER: [u8; 4] = [0xFF, 0xFF, 0xFD, 0x00];
/// The broadcast id.
pub const BROADCAST_ID: u8 = 0xFE;
/// The largest length field accepted (the XL330's receive buffer) \[bytes\].
pub const MAX_LENGTH: usize = 1024;

/// Instruction codes.
pub mod instruction {
    /// Ping.
    pub const PING: u8 = 0x01;
    /// Read.
    pub const READ: u8 = 0x02;
    /// Write.
    pub const WRITE: u8 = 0x03;
    /// Reboot.
    pub const REBOOT: u8 = 0x08;
    /// Status (the servo's answer).
    pub const STATUS: u8 = 0x55;
    /// Sync read.
    pub const SYNC_READ: u8 = 0x82;
    /// Sync write.
    pub const SYNC_WRITE: u8 = 0x83;
}

/// Status packet error codes (the error byte's low 7 bits).
pub mod status_error {
    /// The instruction is not known.
    pub const INSTRUCTION: u8 = 0x02;
    /// The data is out of range.
    pub const DATA_RANGE: u8 = 0x04;
    /// The data is too short or too long.
    pub const DATA_LENGTH: u8 = 0x05;
    /// A read-only address was written, or an EEPROM address with the torque on.
    pub const ACCESS: u8 = 0x07;
}

/// Addresses of the XL330's control table used here (ROBOTIS e-Manual, XL330-M288).
pub mod xl330 {
    /// Model number (2 bytes, read-only).
    pub const MODEL_NUMBER: u16 = 0;
    /// The XL330-M288-T's model number.
    pub const MODEL: u16 = 1200;
    /// Firmware version (1 byte).
    pub const FIRMWARE_VERSION: u16 = 6;
    /// Id (1 byte).
    pub const ID: u16 = 7;
    /// Return delay time (1 byte, 2 µs units).
    pub const RETURN_DELAY_TIME: u16 = 9;
    /// First RAM address: below it, EEPROM (writable only with the torque off).
    pub const RAM_START: u16 = 64;
    /// Torque enable (1 byte: 0 off, 1 on).
    pub const TORQUE_ENABLE: u16 = 64;
    /// LED (1 byte).
    pub const LED: u16 = 65;
    /// Status return level (1 byte).
    pub const STATUS_RETURN_LEVEL: u16 = 68;
    /// Hardware error status (1 byte, read-only).
    pub const HARDWARE_ERROR_STATUS: u16 = 70;
    /// Goal position (4 bytes, signed, ticks).
    pub const GOAL_POSITION: u16 = 116;
    /// Present velocity (4 bytes, signed, 0.229 rev/min units).
    pub const PRESENT_VELOCITY: u16 = 128;
    /// Present position (4 bytes, signed, ticks).
    pub const PRESENT_POSITION: u16 = 132;
    /// Present input voltage (2 bytes, 0.1 V units).
    pub const PRESENT_INPUT_VOLTAGE: u16 = 144;
    /// Present temperature (1 byte, °C).
    pub const PRESENT_TEMPERATURE: u16 = 146;
    /// Size of the table served \[bytes\].
    pub const TABLE_SIZE: usize = 147;
    /// Position ticks per revolution \[-\].
    pub const TICKS_PER_REV: f64 = 4096.0;
    /// The tick of the zero angle (the middle of the range) \[-\].
    pub const TICK_ZERO: f64 = 2048.0;
    /// Largest goal position \[ticks\].
    pub const TICK_MAX: i32 = 4095;
    /// One unit of present velocity \[rad/s\] (0.229 rev/min).
    pub const VELOCITY_UNIT: f64 = 0.229 * core::f64::consts::TAU / 60.0;

    /// The position register value of a servo angle \[rad\] (rounded, clamped to the
    /// register's 0..=4095).
    pub fn ticks_of(angle: f64) -> i32 {
        let t = (TICK_ZERO + angle * TICKS_PER_REV / core::f64::consts::TAU).round();
        if t.is_nan() {
            return TICK_ZERO as i32;
        }
        t.clamp(0.0, TICK_MAX as f64) as i32
    }

    /// The servo angle \[rad\] of a position register value.
    pub fn angle_of(ticks: i32) -> f64 {
        (ticks as f64 - TICK_ZERO) * core::f64::consts::TAU / TICKS_PER_REV
    }
}

/// Why a packet was dropped, counted by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ParseErrors {
    /// Bytes skipped before a header (noise, or the rest of a broken packet).
    pub skipped_bytes: u64,
    /// Packets whose CRC did not match.
    pub crc: u64,
    /// Packets with a length field below 3 or above [`MAX_LENGTH`].
    pub length: u64,
}

/// One instruction packet, its parameters un-stuffed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Instruction {
    /// The id addressed (or [`BROADCAST_ID`]).
    pub id: u8,
    /// The instruction code.
    pub instruction: u8,
    /// The parameters.
    pub params: Vec<u8>,
}

/// Writes one packet (instruction or status) with byte stuffing and CRC into `out`
/// (appended). For a status packet `instruction` is [`instruction::STATUS`] and the
/// first parameter byte is the error.
pub fn encode(id: u8, instruction: u8, params: &[u8], out: &mut Vec<u8>) {
    let start = out.len();
    out.extend_from_slice(&HEADER);
    out.push(id);
    out.extend_from_slice(&[0, 0]);
    out.push(instruction);
    // Byte stuffing: FF FF FD anywhere after the instruction becomes FF FF FD FD.
    for &b in params {
        out.push(b);
        let n = out.len();
        if n - start >= 11 && out[n - 3..n] == [0xFF, 0xFF, 0xFD] {
            out.push(0xFD);
        }
    }
    let length = (out.len() - start - 7 + 2) as u16;
    out[start + 5..start + 7].copy_from_slice(&length.to_le_bytes());
    let crc = crate::crc::dynamixel(&out[start..]);
    out.extend_from_slice(&crc.to_le_bytes());
}

/// A resynchronising parser of instruction packets from a byte stream.
#[derive(Debug, Default)]
pub struct Parser {
    buf: Vec<u8>,
    /// What was dropped so far.
    pub errors: ParseErrors,
}

impl Parser {
    /// Appends bytes read from the wire.
    pub fn push(&mut self, bytes: &[u8]) {
        self.buf.extend_from_slice(bytes);
    }

    /// The next complete packet, if one is buffered; broken packets on the way are
    /// dropped and counted.
    pub fn next_packet(&mut self) -> Option<Instruction> {
        loop {
            let start = find_header(&self.buf);
            let skip = start.unwrap_or(self.buf.len().saturating_sub(3));
            if skip > 0 {
                self.errors.skipped_bytes += skip as u64;
                self.buf.drain(..skip);
            }
            start?;
            if self.buf.len() < 7 {
                return None;
            }
            let length = u16::from_le_bytes([self.buf[5], self.buf[6]]) as usize;
            if !(3..=MAX_LENGTH).contains(&length) {
                self.errors.length += 1;
                self.buf.drain(..1);
                continue;
            }
            let total = 7 + length;
            if self.buf.len() < total {
                return None;
            }
            let crc = u16::from_le_bytes([self.buf[total - 2], self.buf[total - 1]]);
            if crc != crate::crc::dynamixel(&self.buf[..total - 2]) {
                self.errors.crc += 1;
                self.buf.drain(..1);
                continue;
            }
            let packet = Instruction {
                id: self.buf[4],
                instruction: self.buf[7],
                params: unstuff(&self.buf[8..total - 2]),
            };
            self.buf.drain(..total);
            return Some(packet);
        }
    }
}

fn find_header(buf: &[u8]) -> Option<usize> {
    buf.windows(4).position(|w| w == HEADER)
}

fn unstuff(stuffed: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(stuffed.len());
    for (i, &b) in stuffed.iter().enumerate() {
        // The FD that stuffing added follows FF FF FD *on the wire* (a stuffed FD itself
        // breaks the pattern, so FF FF FD FD FD is FF FF FD FD un-stuffed).
        if b == 0xFD && i >= 3 && stuffed[i - 3..i] == [0xFF, 0xFF, 0xFD] {
            continue;
        }
        out.push(b);
    }
    out
}

/// One servo's end of the wire: its id and control table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VirtualServo {
    /// The control table (XL330 layout, [`xl330::TABLE_SIZE`] bytes).
    pub table: Vec<u8>,
}

impl VirtualServo {
    /// An XL330 with this id, torque off, at the zero angle, 7.4 V and 30 °C.
    pub fn xl330(id: u8) -> Self {
        let mut s = Self {
            table: vec![0; xl330::TABLE_SIZE],
        };
        s.set(xl330::MODEL_NUMBER, &xl330::MODEL.to_le_bytes());
        s.table[xl330::FIRMWARE_VERSION as usize] = 52;
        s.table[xl330::ID as usize] = id;
        s.table[xl330::STATUS_RETURN_LEVEL as usize] = 2;
        s.set(xl330::PRESENT_INPUT_VOLTAGE, &74u16.to_le_bytes());
        s.table[xl330::PRESENT_TEMPERATURE as usize] = 30;
        let zero = (xl330::TICK_ZERO as i32).to_le_bytes();
        s.set(xl330::GOAL_POSITION, &zero);
        s.set(xl330::PRESENT_POSITION, &zero);
        s
    }

    /// The id.
    pub fn id(&self) -> u8 {
        self.table[xl330::ID as usize]
    }

    fn set(&mut self, addr: u16, bytes: &[u8]) {
        let a = addr as usize;
        self.table[a..a + bytes.len()].copy_from_slice(bytes);
    }

    /// A 4-byte signed register.
    pub fn i32_at(&self, addr: u16) -> i32 {
        let a = addr as usize;
        i32::from_le_bytes(self.table[a..a + 4].try_into().unwrap_or([0; 4]))
    }

    /// Whether the torque is on.
    pub fn torque_enabled(&self) -> bool {
        self.table[xl330::TORQUE_ENABLE as usize] != 0
    }

    /// Writes what the servo measures: position \[ticks\], velocity \[0.229 rev/min\].
    pub fn set_present(&mut self, position: i32, velocity: i32) {
        self.set(xl330::PRESENT_POSITION, &position.to_le_bytes());
        self.set(xl330::PRESENT_VELOCITY, &velocity.to_le_bytes());
    }

    /// A host write of `data` at `addr`: refused with [`status_error::ACCESS`] for read-only
    /// addresses and for EEPROM with the torque on, [`status_error::DATA_RANGE`] beyond the
    /// table or for a goal position outside 0..=4095.
    fn write(&mut self, addr: u16, data: &[u8]) -> Result<(), u8> {
        let (a, n) = (addr as usize, data.len());
        if a + n > xl330::TABLE_SIZE || n == 0 {
            return Err(status_error::DATA_RANGE);
        }
        let writable = |r: usize| match r as u16 {
            xl330::ID | xl330::RETURN_DELAY_TIME => !self.torque_enabled(),
            xl330::TORQUE_ENABLE | xl330::LED | xl330::STATUS_RETURN_LEVEL => true,
            r => (xl330::GOAL_POSITION..xl330::GOAL_POSITION + 4).contains(&r),
        };
        if !(a..a + n).all(writable) {
            return Err(status_error::ACCESS);
        }
        let goal = xl330::GOAL_POSITION as usize;
        if a < goal + 4 && a + n > goal {
            // The goal as it would be after the write (a partial write merges).
            let mut g = [0u8; 4];
            g.copy_from_slice(&self.table[goal..goal + 4]);
            for (i, &b) in data.iter().enumerate() {
                if (goal..goal + 4).contains(&(a + i)) {
                    g[a + i - goal] = b;
                }
            }
            if !(0..=xl330::TICK_MAX).contains(&i32::from_le_bytes(g)) {
                return Err(status_error::DATA_RANGE);
            }
        }
        self.table[a..a + n].copy_from_slice(data);
        Ok(())
    }

    fn read(&self, addr: u16, len: u16) -> Result<&[u8], u8> {
        let (a, n) = (addr as usize, len as usize);
        if a + n > xl330::TABLE_SIZE || n == 0 {
            return Err(status_error::DATA_RANGE);
        }
        Ok(&self.table[a..a + n])
    }
}

/// The servos' end of one bus: every servo on it.
#[derive(Debug, Clone, Default)]
pub struct ServoEnd {
    /// The servos.
    pub servos: Vec<VirtualServo>,
    /// Instructions served.
    pub served: u64,
    /// Instruction packets with an unknown instruction or malformed parameters.
    pub refused: u64,
}

impl ServoEnd {
    /// The servo with `id`, if on this bus.
    pub fn servo(&self, id: u8) -> Option<&VirtualServo> {
        self.servos.iter().find(|s| s.id() == id)
    }

    fn servo_mut(&mut self, id: u8) -> Option<&mut VirtualServo> {
        self.servos.iter_mut().find(|s| s.id() == id)
    }

    /// Handles one instruction; the status packets to send back are appended to `out`.
    pub fn handle(&mut self, p: &Instruction, out: &mut Vec<u8>) {
        use instruction::*;
        self.served += 1;
        let u16_at = |i: usize| -> Option<u16> {
            Some(u16::from_le_bytes([
                *p.params.get(i)?,
                *p.params.get(i + 1)?,
            ]))
        };
        match p.instruction {
            PING => {
                let ids: Vec<u8> = if p.id == BROADCAST_ID {
                    self.servos.iter().map(VirtualServo::id).collect()
                } else {
                    vec![p.id]
                };
                for id in ids {
                    if let Some(s) = self.servo(id) {
                        let t = &s.table;
                        encode(id, STATUS, &[0, t[0], t[1], t[6]], out);
                    }
                }
            }
            READ | WRITE if p.id == BROADCAST_ID && p.instruction == READ => self.refused += 1,
            READ => {
                let (Some(addr), Some(len)) = (u16_at(0), u16_at(2)) else {
                    return self.error(p.id, status_error::DATA_LENGTH, out);
                };
                let Some(s) = self.servo(p.id) else { return };
                match s.read(addr, len) {
                    Ok(data) => {
                        let mut params = vec![0];
                        params.extend_from_slice(data);
                        encode(p.id, STATUS, &params, out);
                    }
                    Err(e) => self.error(p.id, e, out),
                }
            }
            WRITE => {
                let Some(addr) = u16_at(0) else {
                    return self.error(p.id, status_error::DATA_LENGTH, out);
                };
                let data = &p.params[2..];
                if p.id == BROADCAST_ID {
                    for s in &mut self.servos {
                        let _ = s.write(addr, data);
                    }
                    return;
                }
                let Some(s) = self.servo_mut(p.id) else {
                    return;
                };
                let result = s.write(addr, data);
                match result {
                    Ok(()) => encode(p.id, STATUS, &[0], out),
                    Err(e) => self.error(p.id, e, out),
                }
            }
            REBOOT => {
                if self.servo(p.id).is_some() {
                    encode(p.id, STATUS, &[0], out);
                }
            }
            SYNC_READ => {
                let (Some(addr), Some(len)) = (u16_at(0), u16_at(2)) else {
                    self.refused += 1;
                    return;
                };
                for &id in p.params.get(4..).unwrap_or(&[]) {
                    let Some(s) = self.servo(id) else { continue };
                    match s.read(addr, len) {
                        Ok(data) => {
                            let mut params = vec![0];
                            params.extend_from_slice(data);
                            encode(id, STATUS, &params, out);
                        }
                        Err(e) => encode(id, STATUS, &[e], out),
                    }
                }
            }
            SYNC_WRITE => {
                let (Some(addr), Some(len)) = (u16_at(0), u16_at(2)) else {
                    self.refused += 1;
                    return;
                };
                let block = 1 + len as usize;
                let body = &p.params[4..];
                if len == 0 || !body.len().is_multiple_of(block) {
                    self.refused += 1;
                    return;
                }
                for chunk in body.chunks(block) {
                    if let Some(s) = self.servo_mut(chunk[0]) {
                        let _ = s.write(addr, &chunk[1..]);
                    }
                }
            }
            _ => {
                self.refused += 1;
                if p.id != BROADCAST_ID && self.servo(p.id).is_some() {
                    encode(p.id, STATUS, &[status_error::INSTRUCTION], out);
                }
            }
        }
    }

    fn error(&mut self, id: u8, code: u8, out: &mut Vec<u8>) {
        self.refused += 1;
        if self.servo(id).is_some() {
            encode(id, instruction::STATUS, &[code], out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hex(s: &str) -> Vec<u8> {
        s.split_whitespace()
            .map(|b| u8::from_str_radix(b, 16).unwrap())
            .collect()
    }

    fn parse(bytes: &[u8]) -> Instruction {
        let mut p = Parser::default();
        p.push(bytes);
        let packet = p.next_packet().expect("a packet");
        assert_eq!(p.errors, ParseErrors::default());
        packet
    }

    /// The example packets of ROBOTIS's protocol 2.0 e-Manual: each instruction encodes to
    /// the published bytes and parses back.
    #[test]
    fn the_published_instruction_packets() {
        let cases: [(&str, u8, u8, Vec<u8>); 5] = [
            (
                "FF FF FD 00 01 03 00 01 19 4E",
                1,
                instruction::PING,
                vec![],
            ),
            (
                "FF FF FD 00 01 07 00 02 84 00 04 00 1D 15",
                1,
                instruction::READ,
                hex("84 00 04 00"),
            ),
            (
                "FF FF FD 00 01 09 00 03 74 00 00 02 00 00 CA 89",
                1,
                instruction::WRITE,
                hex("74 00 00 02 00 00"),
            ),
            (
                "FF FF FD 00 FE 09 00 82 84 00 04 00 01 02 CE FA",
                BROADCAST_ID,
                instruction::SYNC_READ,
                hex("84 00 04 00 01 02"),
            ),
            (
                "FF FF FD 00 FE 11 00 83 74 00 04 00 01 96 00 00 00 02 AA 00 00 00 82 87",
                BROADCAST_ID,
                instruction::SYNC_WRITE,
                hex("74 00 04 00 01 96 00 00 00 02 AA 00 00 00"),
            ),
        ];
        for (wire, id, inst, params) in cases {
            let mut out = Vec::new();
            encode(id, inst, &params, &mut out);
            assert_eq!(out, hex(wire), "encoding of instruction {inst:#x}");
            let p = parse(&hex(wire));
            assert_eq!((p.id, p.instruction, p.params), (id, inst, params));
        }
    }

    /// The published status packets: the ping answer of an XM430 (model 1030, firmware
    /// 38) and the read of present position 166.
    #[test]
    fn the_published_status_packets() {
        let mut out = Vec::new();
        encode(1, instruction::STATUS, &hex("00 06 04 26"), &mut out);
        assert_eq!(out, hex("FF FF FD 00 01 07 00 55 00 06 04 26 65 5D"));
        out.clear();
        encode(1, instruction::STATUS, &hex("00 A6 00 00 00"), &mut out);
        assert_eq!(out, hex("FF FF FD 00 01 08 00 55 00 A6 00 00 00 8C C0"));
    }

    /// Byte stuffing: parameters containing FF FF FD get an extra FD, the length counts
    /// it, and parsing removes it.
    #[test]
    fn byte_stuffing_round_trips() {
        let params = hex("74 00 FF FF FD 00 FF FF FD");
        for tricky in ["FF FF FD FD", "FF FF FD FF FF FD", "FD FF FF FD FD FD"] {
            let mut out = Vec::new();
            encode(3, instruction::WRITE, &hex(tricky), &mut out);
            assert_eq!(parse(&out).params, hex(tricky), "{tricky}");
        }
        let mut out = Vec::new();
        encode(3, instruction::WRITE, &params, &mut out);
        assert_eq!(&out[8..19], &hex("74 00 FF FF FD FD 00 FF FF FD FD")[..]);
        assert_eq!(u16::from_le_bytes([out[5], out[6]]) as usize, out.len() - 7);
        assert_eq!(parse(&out).params, params);
    }

    /// Corrupted, truncated and noisy streams: the broken packets are dropped and counted,
    /// the good ones after them still come through.
    #[test]
    fn broken_packets_are_counted_and_skipped() {
        let good = hex("FF FF FD 00 01 03 00 01 19 4E");
        let mut bad_crc = good.clone();
        bad_crc[9] ^= 0x40;
        let truncated = &good[..6];
        let mut p = Parser::default();
        p.push(&[0x12, 0x34]);
        p.push(&bad_crc);
        p.push(truncated);
        p.push(&good);
        p.push(&hex("FF FF FD 00 01 01 00 01"));
        p.push(&good);
        let mut packets = 0;
        while let Some(x) = p.next_packet() {
            assert_eq!(x.instruction, instruction::PING);
            packets += 1;
        }
        assert_eq!(packets, 2);
        // The bad CRC; the truncated packet reads the next header as its length (0xFF03,
        // too long) and the explicit length-1 packet: two length errors.
        assert_eq!(p.errors.crc, 1, "{:?}", p.errors);
        assert_eq!(p.errors.length, 2, "{:?}", p.errors);
        assert!(p.errors.skipped_bytes >= 2, "{:?}", p.errors);
    }

    /// A servo end answers ping, read, write and sync read as the protocol says, and
    /// refuses writes to read-only addresses and out-of-range goals.
    #[test]
    fn the_servo_end_serves_its_table() {
        let mut end = ServoEnd {
            servos: vec![VirtualServo::xl330(1), VirtualServo::xl330(2)],
            ..Default::default()
        };
        let mut out = Vec::new();
        let run = |end: &mut ServoEnd, id, inst, params: &[u8], out: &mut Vec<u8>| {
            out.clear();
            end.handle(
                &Instruction {
                    id,
                    instruction: inst,
                    params: params.to_vec(),
                },
                out,
            );
        };
        run(&mut end, 1, instruction::PING, &[], &mut out);
        let mut expected = Vec::new();
        encode(1, instruction::STATUS, &[0, 0xB0, 0x04, 52], &mut expected);
        assert_eq!(out, expected);
        // Torque on, goal 3000, read back.
        run(&mut end, 2, instruction::WRITE, &[64, 0, 1], &mut out);
        let g = 3000i32.to_le_bytes();
        let mut sw = vec![116, 0, 4, 0, 2];
        sw.extend_from_slice(&g);
        run(
            &mut end,
            BROADCAST_ID,
            instruction::SYNC_WRITE,
            &sw,
            &mut out,
        );
        assert!(out.is_empty());
        assert_eq!(end.servo(2).unwrap().i32_at(116), 3000);
        assert!(end.servo(2).unwrap().torque_enabled());
        // Sync read of present position from both, in the order asked.
        run(
            &mut end,
            BROADCAST_ID,
            instruction::SYNC_READ,
            &[132, 0, 4, 0, 2, 1],
            &mut out,
        );
        let mut expected = Vec::new();
        encode(
            2,
            instruction::STATUS,
            &hex("00 00 08 00 00"),
            &mut expected,
        );
        encode(
            1,
            instruction::STATUS,
            &hex("00 00 08 00 00"),
            &mut expected,
        );
        assert_eq!(out, expected);
        // Refusals.
        run(
            &mut end,
            1,
            instruction::WRITE,
            &[132, 0, 1, 0, 0, 0],
            &mut out,
        );
        assert_eq!(out[8], status_error::ACCESS);
        run(
            &mut end,
            1,
            instruction::WRITE,
            &[116, 0, 0, 0x10, 0, 0],
            &mut out,
        );
        assert_eq!(out[8], status_error::DATA_RANGE);
        run(&mut end, 2, instruction::WRITE, &[7, 0, 9], &mut out);
        assert_eq!(out[8], status_error::ACCESS, "EEPROM with the torque on");
        run(&mut end, 1, 0x7A, &[], &mut out);
        assert_eq!(out[8], status_error::INSTRUCTION);
        run(&mut end, 9, instruction::PING, &[], &mut out);
        assert!(out.is_empty(), "an absent id stays silent");
    }

    #[test]
    fn ticks_and_angles() {
        assert_eq!(xl330::ticks_of(0.0), 2048);
        assert_eq!(xl330::ticks_of(core::f64::consts::PI), 4095);
        assert_eq!(xl330::ticks_of(-core::f64::consts::PI), 0);
        assert_eq!(xl330::ticks_of(f64::NAN), 2048);
        for t in [0, 1, 2047, 2048, 3000, 4095] {
            assert_eq!(xl330::ticks_of(xl330::angle_of(t)), t);
        }
    }
}
