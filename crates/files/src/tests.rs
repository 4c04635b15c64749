use super::*;

/// A scratch directory removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Self {
        let dir =
            std::env::temp_dir().join(format!("shellindent-files-{}-{name}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create scratch directory");
        Scratch(dir)
    }
    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
    fn entries(&self) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(&self.0)
            .expect("list scratch directory")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

#[test]
fn atomic_writes_leave_only_the_finished_files() {
    let dir = Scratch::new("atomic");
    write_atomic(dir.path("a.txt"), b"first").expect("write");
    write_atomic(dir.path("a.txt"), b"second").expect("overwrite");
    assert_eq!(fs::read(dir.path("a.txt")).expect("read"), b"second");
    write_csv(
        dir.path("f.csv"),
        &["delta (m)", "F (N)"],
        [[1.0, 2.0], [3.0, 4.0]],
    )
    .expect("CSV");
    // Overwriting replaces the old contents whole.
    write_csv(dir.path("f.csv"), &["delta (m)", "F (N)"], [[5.0, 6.0]]).expect("CSV again");
    assert_eq!(dir.entries(), ["a.txt", "f.csv"]);
    assert_eq!(
        fs::read_to_string(dir.path("f.csv")).expect("read"),
        "delta (m),F (N)\n5,6\n"
    );
    // A failed write leaves neither a file nor a temporary.
    let err = write_csv(
        dir.path("g.csv"),
        &["a (1)", "b (1)"],
        [vec![1.0, 2.0], vec![3.0]],
    )
    .expect_err("ragged row");
    assert!(err.to_string().contains("row 1"), "{err}");
    assert!(err.to_string().contains("g.csv"), "{err}");
    assert_eq!(dir.entries(), ["a.txt", "f.csv"]);
    // A directory in the way of the rename: error, and the temporary is removed.
    fs::create_dir(dir.path("d.txt")).expect("mkdir");
    fs::write(dir.path("d.txt").join("x"), "x").expect("fill it");
    let err = write_atomic(dir.path("d.txt"), b"x").expect_err("directory in the way");
    assert!(err.to_string().contains("d.txt"), "{err}");
    assert_eq!(dir.entries(), ["a.txt", "d.txt", "f.csv"]);
}

#[test]
fn an_error_while_streaming_keeps_the_old_file() {
    let dir = Scratch::new("stream");
    write_atomic(dir.path("s.vtu"), b"old").expect("write");
    let err = write_atomic_with(dir.path("s.vtu"), |w| {
        w.write_all(b"half of the new")?;
        Err(io::Error::other("the writer failed"))
    })
    .expect_err("fill fails");
    let msg = err.to_string();
    assert!(
        msg.contains("s.vtu") && msg.contains("the writer failed"),
        "{msg}"
    );
    assert_eq!(fs::read(dir.path("s.vtu")).expect("read"), b"old");
    assert_eq!(dir.entries(), ["s.vtu"]);
    // A streamed write larger than the buffer arrives whole.
    let big: Vec<u8> = (0..100_000u32).map(|i| (i % 251) as u8).collect();
    write_atomic_with(dir.path("s.vtu"), |w| {
        for chunk in big.chunks(777) {
            w.write_all(chunk)?;
        }
        Ok(())
    })
    .expect("streamed");
    assert_eq!(fs::read(dir.path("s.vtu")).expect("read"), big);
}

#[test]
fn writing_into_a_missing_directory_is_an_error_naming_the_path() {
    let dir = Scratch::new("missing");
    let target = |f: &str| dir.path("no/such/dir").join(f);
    let errors = [
        write_atomic(target("a.svg"), b"x").expect_err("atomic"),
        write_csv(target("a.csv"), &["x (m)"], [[1.0]]).expect_err("csv"),
        write_atomic(Path::new("/"), b"x").expect_err("no file name"),
        write_csv(dir.path("e.csv"), &[], [[1.0]]).expect_err("no column"),
    ];
    for (e, name) in errors.iter().zip(["a.svg", "a.csv", "/", "e.csv"]) {
        let msg = e.to_string();
        assert!(
            msg.contains(name) && msg.starts_with("cannot write"),
            "{msg}"
        );
        assert_eq!(msg.lines().count(), 1, "{msg}");
    }
    assert!(dir.entries().is_empty());
}

#[test]
fn csv_numbers_read_back_exactly() {
    let dir = Scratch::new("csv");
    let values = [
        0.0,
        -0.0,
        1.0,
        std::f64::consts::PI,
        -2.5e-7,
        6.02214076e23,
        1e-300,
        f64::MAX,
        f64::NAN,
        f64::INFINITY,
        -f64::INFINITY,
    ];
    write_csv(
        dir.path("v.csv"),
        &["v (1)", "name, quoted \"x\""],
        values.iter().map(|&v| [v, 1.0]),
    )
    .expect("CSV");
    let text = fs::read_to_string(dir.path("v.csv")).expect("read");
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("v (1),\"name, quoted \"\"x\"\"\""));
    for (line, want) in lines.zip(values) {
        let field = line.split(',').next().expect("field");
        let got: f64 = field.parse().expect("parses as f64");
        assert!(
            got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()),
            "{field} != {want}"
        );
    }
}
