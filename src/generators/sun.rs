//! Solar position (Radiance's `sun.c`): the simple almanac of old
//! `gensky`, and the Michalsky algorithm (1950–2050) used when a year is
//! given. Angles are radians; longitudes and meridians are positive west.

use std::f64::consts::PI;

const DEG: f64 = PI / 180.0;

/// Where the sky is: latitude north, longitude and standard meridian west.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    pub latitude: f64,
    pub longitude: f64,
    pub meridian: f64,
}

impl Default for Site {
    /// Radiance's defaults (San Francisco).
    fn default() -> Site {
        Site { latitude: 0.66, longitude: 2.13, meridian: 120.0 * DEG }
    }
}

/// Day of the (non-leap) year.
pub fn jdate(month: i32, day: i32) -> i32 {
    const MONTH_START: [i32; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    MONTH_START[(month.clamp(1, 12) - 1) as usize] + day
}

/// Solar declination from the day of the year.
pub fn sdec(jd: i32) -> f64 {
    0.4093 * ((2.0 * PI / 365.0) * f64::from(jd - 81)).sin()
}

/// Circle normalisation into [0, p).
fn norm_cir(mut r: f64, p: f64) -> f64 {
    if !r.is_finite() {
        return r;
    }
    if (r / p).abs() > 1e6 {
        r = r.rem_euclid(p);
    }
    // Step by whole turns as Radiance does (its roundings, not fmod's).
    while r < 0.0 {
        r += p;
    }
    while r >= p {
        r -= p;
    }
    r
}

impl Site {
    /// Hours to add to standard time for solar time on day `jd`.
    pub fn stadj(&self, jd: i32) -> f64 {
        0.170 * ((4.0 * PI / 373.0) * f64::from(jd - 80)).sin()
            - 0.129 * ((2.0 * PI / 355.0) * f64::from(jd - 8)).sin()
            + (12.0 / PI) * (self.meridian - self.longitude)
    }

    /// Solar altitude from declination and solar time (hours).
    pub fn salt(&self, sd: f64, st: f64) -> f64 {
        (self.latitude.sin() * sd.sin() - self.latitude.cos() * sd.cos() * (st * (PI / 12.0)).cos())
            .asin()
    }

    /// Solar azimuth (from south, positive west).
    pub fn sazi(&self, sd: f64, st: f64) -> f64 {
        -(sd.cos() * (st * (PI / 12.0)).sin()).atan2(
            -self.latitude.cos() * sd.sin()
                - self.latitude.sin() * sd.cos() * (st * (PI / 12.0)).cos(),
        )
    }

    /// Almanac Julian date relative to noon UT on 1 January 2000.
    pub fn mjdate(&self, year: i32, month: i32, day: i32, hour: f64) -> f64 {
        let mut jd = jdate(month, day);
        jd += i32::from(month > 2 && year & 3 == 0);
        jd += (year - 1949) * 365 + (year - 1949) / 4;
        let hour = hour + self.meridian * (12.0 / PI);
        f64::from(jd) + hour * (1.0 / 24.0) + (2432916.5 - 2451545.0)
    }

    /// Solar declination, and the solar time when `want_time`, from an
    /// almanac date.
    pub fn msdec(&self, mjd: f64, want_time: bool) -> (f64, Option<f64>) {
        let l0 = norm_cir(280.460 * DEG + 0.9856474 * DEG * mjd, 2.0 * PI);
        let g = norm_cir(357.528 * DEG + 0.9856003 * DEG * mjd, 2.0 * PI);
        let l = l0 + 1.915 * DEG * g.sin() + 0.020 * DEG * (2.0 * g).sin();
        let ep = 23.439 * DEG - 4e-7 * DEG * mjd;
        let sin_l = l.sin();
        let st = want_time.then(|| {
            let ra = (sin_l * ep.cos()).atan2(l.cos());
            let utime = 24.0 * (mjd - mjd.floor()) + 12.0;
            let gmst = 6.697375 + 0.0657098242 * mjd + utime;
            let lmst = gmst - self.longitude * (12.0 / PI);
            norm_cir(lmst - ra * (12.0 / PI) + 12.0, 24.0)
        });
        ((ep.sin() * sin_l).asin(), st)
    }
}

/// The time of day a sky is asked for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct When {
    /// 0 for none (a year-less date uses the simple almanac).
    pub year: i32,
    pub month: i32,
    pub day: i32,
    pub hour: f64,
    /// `hour` is already local solar time.
    pub solar_time: bool,
}

impl Site {
    /// Solar declination and local solar time (hours) at `w`: Michalsky
    /// when a year is given, else the simple almanac.
    pub fn declination_and_time(&self, w: &When) -> (f64, f64) {
        if w.year != 0 {
            let mjd = self.mjdate(w.year, w.month, w.day, w.hour);
            let (sd, st) = self.msdec(mjd, !w.solar_time);
            (sd, st.unwrap_or(w.hour))
        } else {
            let jd = jdate(w.month, w.day);
            let st = if w.solar_time { w.hour } else { w.hour + self.stadj(jd) };
            (sdec(jd), st)
        }
    }
}

/// The unit vector toward the sun (+x east, +y north, +z up) from its
/// altitude and azimuth (from south, positive west).
pub fn direction(altitude: f64, azimuth: f64) -> [f64; 3] {
    [-azimuth.sin() * altitude.cos(), -azimuth.cos() * altitude.cos(), altitude.sin()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spring_noon_in_san_francisco() {
        // gensky 3 21 12 -a 37.8 -o 122 -m 120: solar time 11.74,
        // altitude 51.6, azimuth -6.2 (scene-language.md §5.1).
        let site = Site { latitude: 37.8 * DEG, longitude: 122.0 * DEG, meridian: 120.0 * DEG };
        let jd = jdate(3, 21);
        let st = 12.0 + site.stadj(jd);
        assert_eq!(format!("{st:.2}"), "11.74");
        let sd = sdec(jd);
        assert_eq!(format!("{:.1}", site.salt(sd, st) / DEG), "51.6");
        assert_eq!(format!("{:.1}", site.sazi(sd, st) / DEG), "-6.2");
    }

    #[test]
    fn michalsky_solstice() {
        let site = Site { latitude: 0.0, longitude: 0.0, meridian: 0.0 };
        let (sd, st) = site.msdec(site.mjdate(2000, 6, 21, 12.0), true);
        assert!((sd / DEG - 23.44).abs() < 0.05, "{}", sd / DEG);
        assert!((st.unwrap() - 12.0).abs() < 0.05);
        assert!((norm_cir(-0.5, 2.0) - 1.5).abs() < 1e-15);
    }
}
