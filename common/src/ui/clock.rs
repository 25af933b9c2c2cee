//! The local time, for "reloaded 18:31:02" and for file names a person can read.

use std::time::{SystemTime, UNIX_EPOCH};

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

    #[cfg(unix)]
    pub fn of(moment: SystemTime) -> LocalTime {
        let seconds = epoch_seconds(moment);
        // SAFETY: localtime_r writes only into `tm`, which lives on this stack frame.
        let mut tm: libc::tm = unsafe { std::mem::zeroed() };
        let time = seconds as libc::time_t;
        if unsafe { libc::localtime_r(&time, &mut tm) }.is_null() {
            return utc(seconds);
        }
        LocalTime {
            year: tm.tm_year + 1900,
            month: tm.tm_mon as u32 + 1,
            day: tm.tm_mday as u32,
            hour: tm.tm_hour as u32,
            minute: tm.tm_min as u32,
            second: tm.tm_sec as u32,
        }
    }

    #[cfg(not(unix))]
    pub fn of(moment: SystemTime) -> LocalTime {
        utc(epoch_seconds(moment))
    }
}

fn epoch_seconds(moment: SystemTime) -> i64 {
    moment
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() as i64)
}

/// The civil date of a day count (Howard Hinnant's algorithm), for where there is no
/// local time zone to ask.
fn utc(seconds: i64) -> LocalTime {
    let (days, second_of_day) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let year = (yoe + era * 400 + i64::from(month <= 2)) as i32;
    LocalTime {
        year,
        month,
        day,
        hour: (second_of_day / 3600) as u32,
        minute: (second_of_day / 60 % 60) as u32,
        second: (second_of_day % 60) as u32,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn utc_dates_are_the_calendar_s() {
        // 2026-12-17 18:14:01 UTC, and a leap day.
        let t = super::utc(1_797_531_241);
        assert_eq!((t.year, t.month, t.day), (2026, 12, 17));
        assert_eq!(t.time_of_day(), "18:14:01");
        assert_eq!(t.for_file_name(), "2026-12-17_18-14-01");
        let leap = super::utc(951_782_400); // 2000-02-29 00:00:00
        assert_eq!((leap.year, leap.month, leap.day), (2000, 2, 29));
    }
}
