//! The local time, for "reloaded 18:31:02" and for file names a person can read.

use std::time::SystemTime;

/// A moment's local date and time of day.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalTime {
    pub year: i32,
    pub month: u32,
    pub day: u32,
    pub hour: u32,
    pub minute: u32,
    pub second: u32,
}

impl LocalTime {
    pub fn now() -> LocalTime {
        LocalTime::of(SystemTime::now())
    }

    /// `18:31:02`
    pub fn time_of_day(&self) -> String {
        format!("{:02}:{:02}:{:02}", self.hour, self.minute, self.second)
    }

    /// `2026-12-17_18-31-02`: sorts by time, and has no `:` (which some systems refuse).
    pub fn for_file_name(&self) -> String {
        format!(
            "{}-{:02}-{:02}_{:02}-{:02}-{:02}",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }

    /// In the system's time zone (UTC where it has none that can be read).
    pub fn of(moment: SystemTime) -> LocalTime {
        LocalTime::in_zone(moment, &jiff::tz::TimeZone::system())
    }

    fn in_zone(moment: SystemTime, zone: &jiff::tz::TimeZone) -> LocalTime {
        let zoned = (jiff::Timestamp::try_from(moment))
            .unwrap_or(jiff::Timestamp::UNIX_EPOCH)
            .to_zoned(zone.clone());
        LocalTime {
            year: zoned.year().into(),
            month: zoned.month().unsigned_abs().into(),
            day: zoned.day().unsigned_abs().into(),
            hour: zoned.hour().unsigned_abs().into(),
            minute: zoned.minute().unsigned_abs().into(),
            second: zoned.second().unsigned_abs().into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::time::{Duration, UNIX_EPOCH};

    use super::LocalTime;

    #[test]
    fn dates_are_the_calendar_s() {
        let utc = jiff::tz::TimeZone::UTC;
        // 2026-12-17 18:14:01 UTC, and a leap day.
        let t = LocalTime::in_zone(UNIX_EPOCH + Duration::from_secs(1_797_531_241), &utc);
        assert_eq!((t.year, t.month, t.day), (2026, 12, 17));
        assert_eq!(t.time_of_day(), "18:14:01");
        assert_eq!(t.for_file_name(), "2026-12-17_18-14-01");
        let leap = LocalTime::in_zone(UNIX_EPOCH + Duration::from_secs(951_782_400), &utc);
        assert_eq!((leap.year, leap.month, leap.day), (2000, 2, 29));
        // A zone an hour east of UTC: the hour is the zone's.
        let east = jiff::tz::TimeZone::fixed(jiff::tz::offset(1));
        let t = LocalTime::in_zone(UNIX_EPOCH + Duration::from_secs(1_797_531_241), &east);
        assert_eq!(t.time_of_day(), "19:14:01");
    }
}
