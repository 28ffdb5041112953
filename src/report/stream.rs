//! The per-member files of `assess` written as the members finish (issue 17: a million members
//! in 300 MB), in member order: `members.csv` row by row, `landings.geojson` feature by feature,
//! and the landing placemarks of `paths.kml` into a part file that [`StreamedLandings::write_kml`]
//! wraps into the document once the run's totals (its header) are known. The bytes are those of
//! [`crate::report::tables::members_csv`], [`crate::report::landings_geojson`] and
//! [`crate::report::paths_kml`] over the same outcomes (tested).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::Error;
use crate::ensemble::MemberOutcome;
use crate::plan::Profile;
use crate::report::OutputDir;
use crate::report::geojson::{LANDINGS_HEAD, LANDINGS_TAIL, landing_feature};
use crate::report::kml::{PATHS_KML_TAIL, landing_placemark, paths_kml_head};
use crate::report::model::{LandingPoint, ReportData};
use crate::report::tables::{member_rows, members_csv_header_for};
use crate::report::write::{LANDINGS_GEOJSON, PATHS_KML};

/// `members.csv`'s file name.
pub const MEMBERS_CSV: &str = "members.csv";

/// The landing placemarks of `paths.kml`, while they are being written (removed once the
/// document is assembled; hidden, in the temporary output folder).
const KML_PART: &str = ".paths.kml.landings.part";

/// The end point of an outcome as the report files print it (members without a finite end point
/// have none).
pub fn landing_of(o: &MemberOutcome) -> Option<LandingPoint> {
    o.end.lat_deg.is_finite().then_some(LandingPoint {
        member: o.member,
        lat: o.end.lat_deg,
        lon: o.end.lon_deg,
        status: o.status,
        time_unix_s: o.end.time_unix_s,
    })
}

struct Stream {
    path: PathBuf,
    out: BufWriter<File>,
}

impl Stream {
    fn create(dir: &Path, name: &str, head: &str) -> crate::Result<Stream> {
        let path = dir.join(name);
        let file = File::create(&path).map_err(|e| Error::io(path.display(), e))?;
        let mut s = Stream {
            path,
            out: BufWriter::with_capacity(1 << 16, file),
        };
        s.put(head)?;
        Ok(s)
    }

    fn put(&mut self, text: &str) -> crate::Result<()> {
        self.out
            .write_all(text.as_bytes())
            .map_err(|e| Error::io(self.path.display(), e))
    }

    fn close(mut self) -> crate::Result<PathBuf> {
        self.out
            .flush()
            .map_err(|e| Error::io(self.path.display(), e))?;
        Ok(self.path)
    }
}

/// The three per-member files of one output folder, open for appending members in order.
pub struct MemberFiles {
    zone_ids: Vec<String>,
    /// Which draw columns are filled ([`crate::report::tables::draw_fields`]).
    profile: Profile,
    members: Stream,
    landings: Stream,
    placemarks: Stream,
    landings_written: u64,
    /// Reused text buffer (one member's text at a time).
    buf: String,
}

/// The landing placemarks written by [`MemberFiles`], waiting for `paths.kml`'s header.
pub struct StreamedLandings {
    part: PathBuf,
}

impl MemberFiles {
    /// Start `members.csv`, `landings.geojson` and the placemark part in `dir`'s folder.
    pub fn create(
        dir: &OutputDir,
        zone_ids: Vec<String>,
        profile: Profile,
    ) -> crate::Result<MemberFiles> {
        MemberFiles::create_for(dir, zone_ids, profile, false)
    }

    /// [`MemberFiles::create`], with `members.csv`'s `nwp_member` column when `nwp` (NWP
    /// ensemble members are flown).
    pub fn create_for(
        dir: &OutputDir,
        zone_ids: Vec<String>,
        profile: Profile,
        nwp: bool,
    ) -> crate::Result<MemberFiles> {
        let d = dir.path();
        Ok(MemberFiles {
            zone_ids,
            profile,
            members: Stream::create(d, MEMBERS_CSV, &members_csv_header_for(nwp))?,
            landings: Stream::create(d, LANDINGS_GEOJSON, LANDINGS_HEAD)?,
            placemarks: Stream::create(d, KML_PART, "")?,
            landings_written: 0,
            buf: String::with_capacity(1024),
        })
    }

    /// Append one member (members must come in member order).
    pub fn push(&mut self, o: &MemberOutcome) -> crate::Result<()> {
        self.buf.clear();
        member_rows(
            std::slice::from_ref(o),
            &self.zone_ids,
            self.profile,
            &mut self.buf,
        );
        self.members.put(&self.buf)?;
        if let Some(l) = landing_of(o) {
            self.buf.clear();
            if self.landings_written > 0 {
                self.buf.push_str(",\n");
            }
            landing_feature(&mut self.buf, &l);
            self.landings.put(&self.buf)?;
            self.buf.clear();
            landing_placemark(&mut self.buf, &l);
            self.placemarks.put(&self.buf)?;
            self.landings_written += 1;
        }
        Ok(())
    }

    /// Close `members.csv` and `landings.geojson`; the placemarks wait for
    /// [`StreamedLandings::write_kml`].
    pub fn finish(mut self) -> crate::Result<StreamedLandings> {
        self.members.close()?;
        let tail = if self.landings_written == 0 {
            "]}\n"
        } else {
            LANDINGS_TAIL
        };
        self.landings.put(tail)?;
        self.landings.close()?;
        let part = self.placemarks.close()?;
        Ok(StreamedLandings { part })
    }
}

impl StreamedLandings {
    /// Write `paths.kml` into `dir` (the folder the files were streamed into): `data`'s head,
    /// the streamed placemarks, the tail; then remove the part file.
    pub fn write_kml(self, dir: &Path, data: &ReportData) -> crate::Result<()> {
        let path = dir.join(PATHS_KML);
        let io = |e| Error::io(path.display(), e);
        let mut out = BufWriter::new(File::create(&path).map_err(io)?);
        out.write_all(paths_kml_head(data).as_bytes()).map_err(io)?;
        let mut part = File::open(&self.part).map_err(|e| Error::io(self.part.display(), e))?;
        std::io::copy(&mut part, &mut out).map_err(io)?;
        out.write_all(PATHS_KML_TAIL.as_bytes()).map_err(io)?;
        out.flush().map_err(io)?;
        std::fs::remove_file(&self.part).map_err(|e| Error::io(self.part.display(), e))
    }
}
