use shieldpose::design_axis::*;
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let bytes = std::fs::read(&a[1]).unwrap();
    let alignment = a.get(2).filter(|s| !s.is_empty()).cloned();
    let unit = a.get(3).and_then(|u| LinearUnit::from_project(u));
    match DesignAxis::parse_with(
        &bytes,
        &a[1],
        &AxisOptions {
            alignment,
            linear_unit: unit,
        },
    ) {
        Err(e) => println!("ERR {e}"),
        Ok(ax) => {
            for w in ax.warnings() {
                println!("{w}");
            }
            println!(
                "range {} {} profile {:?}",
                ax.start_chainage(),
                ax.end_chainage(),
                ax.profile_range()
            );
            if let DesignAxis::Elements(x) = &ax {
                println!(
                    "unit {:?} name {} n {} eqs {:?}",
                    x.unit,
                    x.name,
                    x.alignment.elements().len(),
                    x.stations
                );
            }
        }
    }
}
