//! The foot-sensor board's wire format (both ends: the host's parser and the board's
//! encoder, which the virtual robot uses; `board/dany_board.c` is the same encoder in C).
//!
//! The host polls: it sends the 6-byte [`REQUEST`] and the board answers with one
//! [`FRAME_LEN`]-byte frame, all little-endian:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 2 | sync `A5 5A` |
//! | 2 | 1 | version (1) |
//! | 3 | 1 | flags: bit 0 the IMU fields are valid, bit 1 an ADC channel saturated |
//! | 4 | 2 | sequence number (u16, +1 per frame, wraps) |
//! | 6 | 12 | six ADC codes (u16, in the board's channel order) |
//! | 18 | 20 | IMU: roll, pitch \[rad\], gyro x, y, z \[rad/s\] (f32, torso frame) |
//! | 38 | 2 | CRC-16/CCITT-FALSE of bytes 0..38 |
//!
//! A frame with a bad CRC or version, a truncated frame and a frame whose sequence number
//! is not newer than the last one accepted are rejected and counted ([`FrameErrors`]).

/// Number of force channels.
pub const CHANNELS: usize = 6;
/// Frame length \[bytes\].
pub const FRAME_LEN: usize = 40;
/// The sync bytes.
pub const SYNC: [u8; 2] = [0xA5, 0x5A];
/// The frame version.
pub const VERSION: u8 = 1;
/// Flag: the IMU fields are valid.
pub const FLAG_IMU: u8 = 1;
/// Flag: an ADC channel is at full scale.
pub const FLAG_SATURATED: u8 = 2;
/// The host's request for one frame: sync, command 1 (read), 0, CRC.
pub const REQUEST: [u8; 6] = {
    let body = [0xA5, 0x5A, 0x01, 0x00];
    let crc = crate::crc::ccitt(&body).to_le_bytes();
    [body[0], body[1], body[2], body[3], crc[0], crc[1]]
};
/// Largest ADC code (12-bit converter).
pub const ADC_MAX: u16 = 4095;

/// One frame's content.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorFrame {
    /// Sequence number.
    pub seq: u16,
    /// Flags ([`FLAG_IMU`], [`FLAG_SATURATED`]).
    pub flags: u8,
    /// ADC codes, board channel order.
    pub codes: [u16; CHANNELS],
    /// Torso roll \[rad\].
    pub roll: f32,
    /// Torso pitch \[rad\].
    pub pitch: f32,
    /// Gyroscope, torso frame \[rad/s\].
    pub gyro: [f32; 3],
}

impl SensorFrame {
    /// The frame's bytes.
    pub fn encode(&self) -> [u8; FRAME_LEN] {
        let mut b = [0u8; FRAME_LEN];
        b[0..2].copy_from_slice(&SYNC);
        b[2] = VERSION;
        b[3] = self.flags;
        b[4..6].copy_from_slice(&self.seq.to_le_bytes());
        for (i, c) in self.codes.iter().enumerate() {
            b[6 + 2 * i..8 + 2 * i].copy_from_slice(&c.to_le_bytes());
        }
        let imu = [
            self.roll,
            self.pitch,
            self.gyro[0],
            self.gyro[1],
            self.gyro[2],
        ];
        for (i, v) in imu.iter().enumerate() {
            b[18 + 4 * i..22 + 4 * i].copy_from_slice(&v.to_le_bytes());
        }
        let crc = crate::crc::ccitt(&b[..FRAME_LEN - 2]);
        b[FRAME_LEN - 2..].copy_from_slice(&crc.to_le_bytes());
        b
    }

    /// Decodes one frame's bytes (no sequence check).
    pub fn decode(b: &[u8; FRAME_LEN]) -> Result<Self, FrameError> {
        if b[0..2] != SYNC {
            return Err(FrameError::Sync);
        }
        let crc = u16::from_le_bytes([b[FRAME_LEN - 2], b[FRAME_LEN - 1]]);
        if crc != crate::crc::ccitt(&b[..FRAME_LEN - 2]) {
            return Err(FrameError::Crc);
        }
        if b[2] != VERSION {
            return Err(FrameError::Version);
        }
        let f32_at = |i: usize| f32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        let mut codes = [0u16; CHANNELS];
        for (i, c) in codes.iter_mut().enumerate() {
            *c = u16::from_le_bytes([b[6 + 2 * i], b[7 + 2 * i]]);
        }
        Ok(Self {
            seq: u16::from_le_bytes([b[4], b[5]]),
            flags: b[3],
            codes,
            roll: f32_at(18),
            pitch: f32_at(22),
            gyro: [f32_at(26), f32_at(30), f32_at(34)],
        })
    }

    /// Whether the IMU fields are valid.
    pub fn has_imu(&self) -> bool {
        self.flags & FLAG_IMU != 0
    }
}

/// Why a frame was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameError {
    /// No sync bytes where a frame should start.
    Sync,
    /// The CRC does not match.
    Crc,
    /// An unknown version.
    Version,
    /// The sequence number is not newer than the last frame's.
    OutOfOrder,
}

/// Rejected frames and bytes, by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameErrors {
    /// Bytes skipped while looking for the sync bytes.
    pub skipped_bytes: u64,
    /// Frames with a bad CRC.
    pub crc: u64,
    /// Frames of an unknown version.
    pub version: u64,
    /// Frames not newer than the last one (repeated or late).
    pub out_of_order: u64,
}

/// Frames not newer than the last one, in a row, after which the sequence is taken afresh
/// (the board rebooted).
pub const RESYNC_AFTER: u32 = 3;

/// A resynchronising frame parser on the host.
#[derive(Debug, Clone)]
pub struct FrameParser {
    buf: [u8; 4 * FRAME_LEN],
    len: usize,
    last_seq: Option<u16>,
    stale_in_row: u32,
    /// What was rejected so far.
    pub errors: FrameErrors,
}

impl Default for FrameParser {
    fn default() -> Self {
        Self {
            buf: [0; 4 * FRAME_LEN],
            len: 0,
            last_seq: None,
            stale_in_row: 0,
            errors: FrameErrors::default(),
        }
    }
}

impl FrameParser {
    /// Free room in the buffer (read at most this many bytes before [`Self::push`]).
    pub fn room(&self) -> usize {
        self.buf.len() - self.len
    }

    /// Appends bytes from the wire (beyond [`Self::room`], the oldest bytes are dropped
    /// and counted as skipped). Allocates nothing.
    pub fn push(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if self.len == self.buf.len() {
                self.drop_front(1);
                self.errors.skipped_bytes += 1;
            }
            self.buf[self.len] = b;
            self.len += 1;
        }
    }

    fn drop_front(&mut self, n: usize) {
        self.buf.copy_within(n..self.len, 0);
        self.len -= n;
    }

    /// The next accepted frame in the buffer, if a whole one is there.
    pub fn next_frame(&mut self) -> Option<SensorFrame> {
        loop {
            let start = (0..self.len.saturating_sub(1))
                .find(|&i| self.buf[i] == SYNC[0] && self.buf[i + 1] == SYNC[1]);
            let skip = start.unwrap_or(self.len.saturating_sub(1));
            if skip > 0 {
                self.errors.skipped_bytes += skip as u64;
                self.drop_front(skip);
            }
            if self.len < FRAME_LEN {
                return None;
            }
            let mut frame = [0u8; FRAME_LEN];
            frame.copy_from_slice(&self.buf[..FRAME_LEN]);
            match SensorFrame::decode(&frame) {
                Ok(f) => {
                    self.drop_front(FRAME_LEN);
                    if let Some(last) = self.last_seq
                        && f.seq.wrapping_sub(last).wrapping_sub(1) >= u16::MAX / 2
                        && self.stale_in_row < RESYNC_AFTER
                    {
                        // Not newer: a repeated or late frame; after RESYNC_AFTER of them in a
                        // row, the board restarted its count (a reboot) and the next is taken.
                        self.errors.out_of_order += 1;
                        self.stale_in_row += 1;
                        continue;
                    }
                    self.stale_in_row = 0;
                    self.last_seq = Some(f.seq);
                    return Some(f);
                }
                Err(e) => {
                    match e {
                        FrameError::Version => self.errors.version += 1,
                        _ => self.errors.crc += 1,
                    }
                    self.drop_front(1);
                }
            }
        }
    }

    /// Forgets buffered bytes (not the counters or the last sequence number).
    pub fn clear(&mut self) {
        self.len = 0;
    }
}

/// One channel's calibration: force \[N\] = `gain`·(code − `zero`) + `quadratic`·(code − `zero`)².
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Calibration {
    /// The code with the foot unloaded \[-\].
    pub zero: f64,
    /// Newtons per code \[N\].
    pub gain: f64,
    /// Second-order term \[N\] (0 for a linear fit).
    #[serde(default)]
    pub quadratic: f64,
}

impl Default for Calibration {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Calibration {
    /// 12-bit codes, 100 codes of offset, 0.01 N per code (0–40 N).
    pub const DEFAULT: Self = Self {
        zero: 100.0,
        gain: 0.01,
        quadratic: 0.0,
    };

    /// The force of a code \[N\].
    pub fn force(&self, code: u16) -> f64 {
        let d = code as f64 - self.zero;
        self.gain * d + self.quadratic * d * d
    }

    /// The code of a force \[N\] (the board's view; linear part only, rounded, clamped to
    /// 0..=[`ADC_MAX`]); the second value says whether it saturated.
    pub fn code(&self, force: f64) -> (u16, bool) {
        let c = (self.zero + force / self.gain).round();
        if !c.is_finite() || c < 0.0 {
            return (0, c.is_finite());
        }
        if c > ADC_MAX as f64 {
            return (ADC_MAX, true);
        }
        (c as u16, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(seq: u16) -> SensorFrame {
        SensorFrame {
            seq,
            flags: FLAG_IMU,
            codes: [100, 200, 300, 4095, 0, 1234],
            roll: 0.05,
            pitch: -0.01,
            gyro: [0.1, -0.2, 0.3],
        }
    }

    #[test]
    fn a_frame_round_trips_and_has_its_fields_where_the_table_says() {
        let f = frame(7);
        let b = f.encode();
        assert_eq!(&b[0..6], &[0xA5, 0x5A, 1, FLAG_IMU, 7, 0]);
        assert_eq!(&b[6..8], &100u16.to_le_bytes());
        assert_eq!(&b[18..22], &0.05f32.to_le_bytes());
        assert_eq!(SensorFrame::decode(&b), Ok(f));
        assert_eq!(REQUEST[..4], [0xA5, 0x5A, 1, 0]);
    }

    #[test]
    fn corrupted_truncated_and_out_of_order_frames_are_rejected_and_counted() {
        let mut p = FrameParser::default();
        let mut bad = frame(1).encode();
        bad[10] ^= 1;
        let mut old_version = frame(4).encode();
        old_version[2] = 9;
        let crc = crate::crc::ccitt(&old_version[..38]).to_le_bytes();
        old_version[38..].copy_from_slice(&crc);
        let chunks: Vec<Vec<u8>> = vec![
            vec![0x00, 0xA5],
            bad.to_vec(),
            frame(2).encode()[..20].to_vec(), // truncated
            frame(3).encode().to_vec(),
            old_version.to_vec(),
            frame(2).encode().to_vec(), // late
            frame(5).encode().to_vec(),
        ];
        let mut got = Vec::new();
        for c in chunks {
            p.push(&c);
            while let Some(f) = p.next_frame() {
                got.push(f.seq);
            }
        }
        assert_eq!(got, vec![3, 5]);
        assert!(p.errors.crc >= 2, "{:?}", p.errors);
        assert_eq!(p.errors.version, 1);
        assert_eq!(p.errors.out_of_order, 1);
    }

    #[test]
    fn sequence_numbers_wrap() {
        let mut p = FrameParser::default();
        for s in [65534, 65535, 0, 1] {
            p.push(&frame(s).encode());
            assert_eq!(p.next_frame().map(|f| f.seq), Some(s));
        }
    }

    #[test]
    fn calibration_inverts_within_one_code() {
        let c = Calibration::DEFAULT;
        for f in [0.0, 0.004, 1.0, 7.3, 39.9] {
            let (code, sat) = c.code(f);
            assert!(!sat);
            assert!((c.force(code) - f).abs() <= 0.5 * c.gain + 1e-12, "{f}");
        }
        assert_eq!(c.code(1e6), (ADC_MAX, true));
        assert_eq!(c.code(-5.0), (0, true));
    }

    #[test]
    fn a_rebooted_board_is_followed_after_three_stale_frames() {
        let mut p = FrameParser::default();
        let mut got = Vec::new();
        for s in [500, 501, 0, 1, 2, 3, 4] {
            p.push(&frame(s).encode());
            got.extend(p.next_frame().map(|f| f.seq));
        }
        assert_eq!(got, vec![500, 501, 3, 4]);
        assert_eq!(p.errors.out_of_order, 3);
    }

    proptest::proptest! {
        /// Valid frames hidden in random noise: exactly those frames come out, unchanged,
        /// in order, and the parser never panics.
        #[test]
        fn frames_in_noise_come_out_exactly(
            chunks in proptest::collection::vec(
                (proptest::collection::vec(proptest::num::u8::ANY, 0..60), proptest::num::u16::ANY),
                1..8,
            )
        ) {
            let mut p = FrameParser::default();
            let mut sent = Vec::new();
            let mut got = Vec::new();
            for (k, (noise, imu)) in chunks.iter().enumerate() {
                // Noise without the sync pair, so that it cannot start a frame of its own.
                let noise: Vec<u8> = noise.iter().map(|&b| if b == SYNC[0] { 0 } else { b }).collect();
                let f = SensorFrame { seq: k as u16, roll: *imu as f32, ..frame(0) };
                sent.push(f);
                p.push(&noise);
                p.push(&f.encode());
                while let Some(g) = p.next_frame() {
                    got.push(g);
                }
            }
            proptest::prop_assert_eq!(got, sent);
        }
    }
}
