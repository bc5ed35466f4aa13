fn main() {
    let a: Vec<String> = std::env::args().collect();
    match obtea_pddl::from_files(a[1].as_ref(), a[2].as_ref()) {
        Ok(imp) => {
            let sc = &imp.scenario;
            println!("{:?} goal {}", imp.stats, imp.goal.text);
            for x in &sc.actions {
                let add: Vec<_> = x
                    .add
                    .ones()
                    .map(|i| sc.atom_name(i as u32).to_string())
                    .collect();
                let del: Vec<_> = x
                    .del
                    .ones()
                    .map(|i| sc.atom_name(i as u32).to_string())
                    .collect();
                println!(
                    "{} pre {} add {:?} del {:?} cost {}",
                    x.name,
                    sc.condition_text(&x.pre),
                    add,
                    del,
                    x.cost
                );
            }
            println!("init {:?}", sc.state_names(&sc.initial_state));
        }
        Err(e) => println!("ERR {e}"),
    }
}
