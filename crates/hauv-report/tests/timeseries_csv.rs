//! timeseries.csv: the header is the log's column names, one row per record, and every field
//! reads back as the record's own number (the shortest round-trip text of each).

use hauv_model::ValidParams;
use hauv_sim::{Mission, simulate};

#[test]
fn the_csv_is_the_log_number_for_number() {
    let run = simulate(&Mission::sampling(), &ValidParams::folaga(), &mut |_| {});
    let csv = hauv_report::timeseries_csv(&run).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), run.log.column_names().join(","));
    let mut n = 0;
    for (line, r) in lines.zip(&run.log.records) {
        let got: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        let want = r.values();
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.to_bits(), w.to_bits(), "t = {}", r.t);
        }
        n += 1;
    }
    assert!(n > 100 && n == run.log.records.len());
    assert_eq!(csv.lines().count(), n + 1);
}
