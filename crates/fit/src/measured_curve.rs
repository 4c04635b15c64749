//! Reading a measured force–depth curve: a CSV or whitespace-separated table, columns by
//! name (header) or by 1-based index, units by flag, optional per-point uncertainty of the
//! force. Every rejection is one line naming the line, the column or the value.

use std::fmt;

/// A length unit for depths.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DepthUnit {
    Nm,
    Um,
    Mm,
    M,
}

/// A force unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceUnit {
    PN,
    NN,
    UN,
    MN,
    N,
}

impl DepthUnit {
    pub fn parse(s: &str) -> Result<Self, String> {
        Ok(match s {
            "nm" => DepthUnit::Nm,
            "um" | "µm" | "μm" => DepthUnit::Um,
            "mm" => DepthUnit::Mm,
            "m" => DepthUnit::M,
            _ => return Err(format!("depth unit `{s}` is not one of nm, um, mm, m")),
        })
    }
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            DepthUnit::Nm => 1e-9,
            DepthUnit::Um => 1e-6,
            DepthUnit::Mm => 1e-3,
            DepthUnit::M => 1.0,
        }
    }
}

impl ForceUnit {
    pub fn parse(s: &str) -> Result<Self, String> {
        Ok(match s {
            "pN" => ForceUnit::PN,
            "nN" => ForceUnit::NN,
            "uN" | "µN" | "μN" => ForceUnit::UN,
            "mN" => ForceUnit::MN,
            "N" => ForceUnit::N,
            _ => return Err(format!("force unit `{s}` is not one of pN, nN, uN, mN, N")),
        })
    }
    /// Newtons per unit.
    pub fn newtons(self) -> f64 {
        match self {
            ForceUnit::PN => 1e-12,
            ForceUnit::NN => 1e-9,
            ForceUnit::UN => 1e-6,
            ForceUnit::MN => 1e-3,
            ForceUnit::N => 1.0,
        }
    }
}

/// A column: by header name, or by 1-based index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Column {
    Name(String),
    Index(usize),
}

impl Column {
    /// A positive integer is an index, anything else a name.
    pub fn parse(s: &str) -> Self {
        match s.parse::<usize>() {
            Ok(i) if i >= 1 => Column::Index(i),
            _ => Column::Name(s.to_string()),
        }
    }
}

impl fmt::Display for Column {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Column::Name(n) => write!(f, "`{n}`"),
            Column::Index(i) => write!(f, "{i}"),
        }
    }
}

/// How to read the table.
#[derive(Debug, Clone)]
pub struct Layout {
    pub depth: Column,
    pub force: Column,
    pub sigma: Option<Column>,
    pub depth_unit: DepthUnit,
    pub force_unit: ForceUnit,
}

/// A measured curve in SI units (m, N), in the order of the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub depth: Vec<f64>,
    pub force: Vec<f64>,
    /// The force's standard uncertainty (N), if given.
    pub sigma: Option<Vec<f64>>,
}

fn split(line: &str) -> Vec<&str> {
    if line.contains(',') {
        line.split(',').map(str::trim).collect()
    } else if line.contains(';') {
        line.split(';').map(str::trim).collect()
    } else {
        line.split_whitespace().collect()
    }
}

fn is_number(s: &str) -> bool {
    s.parse::<f64>().is_ok()
}

/// A header cell's name without a unit in brackets: `depth (m)` → `depth`.
fn bare(name: &str) -> &str {
    let n = name.trim().trim_matches('"');
    match n.find(['(', '[']) {
        Some(i) => n[..i].trim(),
        None => n,
    }
}

/// Parse `text` (`source` names it in messages).
pub fn read(text: &str, layout: &Layout, source: &str) -> Result<Curve, String> {
    let mut header: Option<Vec<String>> = None;
    let mut idx: Option<(usize, usize, Option<usize>)> = None;
    let (mut depth, mut force, mut sigma) = (vec![], vec![], vec![]);
    let resolve = |col: &Column, header: &Option<Vec<String>>, ncols: usize, what: &str| match col {
        Column::Index(i) => {
            if *i <= ncols {
                Ok(i - 1)
            } else {
                Err(format!(
                        "{source}: the {what} column {i} does not exist (the table has {ncols} columns)"
                    ))
            }
        }
        Column::Name(n) => match header {
            Some(h) => h
                .iter()
                .position(|c| c == n || bare(c) == n)
                .ok_or_else(|| {
                    format!(
                        "{source}: no {what} column named `{n}` (the header has {})",
                        h.join(", ")
                    )
                }),
            None => Err(format!(
                "{source}: the {what} column is named `{n}` but the table has no header line"
            )),
        },
    };
    for (lineno, raw) in text.lines().enumerate() {
        let lineno = lineno + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells = split(line);
        if idx.is_none() {
            if header.is_none() && depth.is_empty() && !cells.iter().all(|c| is_number(c)) {
                header = Some(
                    cells
                        .iter()
                        .map(|c| c.trim_matches('"').to_string())
                        .collect(),
                );
                continue;
            }
            let n = cells.len();
            let d = resolve(&layout.depth, &header, n, "depth")?;
            let f = resolve(&layout.force, &header, n, "force")?;
            let s = match &layout.sigma {
                Some(c) => Some(resolve(c, &header, n, "uncertainty")?),
                None => None,
            };
            idx = Some((d, f, s));
        }
        let Some((di, fi, si)) = idx else { continue };
        let cell = |i: usize, what: &str| -> Result<f64, String> {
            let c = cells.get(i).ok_or_else(|| {
                format!(
                    "{source}:{lineno}: line has {} columns, the {what} is in column {}",
                    cells.len(),
                    i + 1
                )
            })?;
            let v: f64 = c.parse().map_err(|_| {
                format!(
                    "{source}:{lineno}: column {} ({what}): `{c}` is not a number",
                    i + 1
                )
            })?;
            if !v.is_finite() {
                return Err(format!(
                    "{source}:{lineno}: column {} ({what}): {c} is not a finite number",
                    i + 1
                ));
            }
            Ok(v)
        };
        let d = cell(di, "depth")? * layout.depth_unit.metres();
        let f = cell(fi, "force")? * layout.force_unit.newtons();
        if f < 0.0 {
            return Err(format!(
                "{source}:{lineno}: the force {} is negative (a point indenter only pushes: forces must be ≥ 0)",
                f / layout.force_unit.newtons()
            ));
        }
        if let Some(si) = si {
            let s = cell(si, "uncertainty")? * layout.force_unit.newtons();
            if s <= 0.0 {
                return Err(format!(
                    "{source}:{lineno}: the uncertainty {} must be > 0",
                    s / layout.force_unit.newtons()
                ));
            }
            sigma.push(s);
        }
        if let Some(&prev) = depth.last() {
            if d <= prev {
                return Err(format!(
                    "{source}:{lineno}: the depth {} is not larger than the previous one, {} (depths must increase)",
                    d / layout.depth_unit.metres(),
                    prev / layout.depth_unit.metres()
                ));
            }
        }
        depth.push(d);
        force.push(f);
    }
    if depth.is_empty() {
        return Err(format!("{source}: no data lines"));
    }
    Ok(Curve {
        depth,
        force,
        sigma: layout.sigma.as_ref().map(|_| sigma),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout() -> Layout {
        Layout {
            depth: Column::parse("depth"),
            force: Column::parse("force"),
            sigma: None,
            depth_unit: DepthUnit::Nm,
            force_unit: ForceUnit::NN,
        }
    }

    #[test]
    fn reads_csv_with_units_and_whitespace_by_index() {
        let c = read("depth (nm),force (nN)\n1,2\n3,4.5\n", &layout(), "x").expect("reads");
        assert!((c.depth[0] - 1e-9).abs() < 1e-24 && (c.depth[1] - 3e-9).abs() < 1e-24);
        assert!((c.force[1] - 4.5e-9).abs() < 1e-24);
        let mut l = layout();
        l.depth = Column::parse("2");
        l.force = Column::parse("1");
        l.depth_unit = DepthUnit::M;
        l.force_unit = ForceUnit::N;
        let c = read("# comment\n5 0.1\n6 0.2\n", &l, "x").expect("reads");
        assert_eq!(c.depth, vec![0.1, 0.2]);
        assert_eq!(c.force, vec![5.0, 6.0]);
    }

    #[test]
    fn rejections_name_the_line_and_column() {
        let l = layout();
        let e = read("depth,force\n1,2\n2,x\n", &l, "f.csv").expect_err("bad");
        assert!(e.contains("f.csv:3") && e.contains("column 2"), "{e}");
        let e = read("depth,force\n1,2\n1,3\n", &l, "f.csv").expect_err("bad");
        assert!(e.contains("f.csv:3") && e.contains("increase"), "{e}");
        let e = read("depth,force\n1,-2\n", &l, "f.csv").expect_err("bad");
        assert!(e.contains("negative"), "{e}");
        let e = read("depth,force\n1,NaN\n", &l, "f.csv").expect_err("bad");
        assert!(e.contains("finite"), "{e}");
        let e = read("d,force\n1,2\n", &l, "f.csv").expect_err("bad");
        assert!(e.contains("no depth column named"), "{e}");
    }
}
