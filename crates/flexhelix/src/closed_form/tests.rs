use super::*;
use crate::numerics::vec3::{add, cross, dot, scale, sub};

const ALL: [LoadKind; 6] = [
    LoadKind::AxialFlow,
    LoadKind::Rotation,
    LoadKind::Weight,
    LoadKind::Field,
    LoadKind::EndForceAxis,
    LoadKind::EndForceTip,
];

fn rel(a: f64, b: f64) -> f64 {
    if a == b { 0.0 } else { (a - b).abs() / b.abs() }
}

/// (alpha, L/R, C/A, [f_t, f_r, f_w, f_f, f_axis, f_tip]) computed by
/// tools/derive_closed_forms.py with mpmath at 50 digits (our derived formulas, not the paper's).
#[allow(clippy::excessive_precision)]
const REFERENCE: [(f64, f64, f64, [f64; 6]); 10] = [
    (
        0.5,
        20.0,
        1.0,
        [
            1.07721540268409576558173619457,
            1.97182956825277192199281897287,
            0.538607701342047882790868097286,
            1.78500248024552191736386060893,
            1.01699974324951534103615616962,
            2.03399948649903068207231233924,
        ],
    ),
    (
        -0.9,
        7.3,
        1.0,
        [
            1.1967368727043926716400951165,
            -0.949671918999795715813520300427,
            0.598368436352196335820047558249,
            1.3596067999218148631186666283,
            1.09361727555968685027480802957,
            2.18723455111937370054961605914,
        ],
    ),
    (
        1.3,
        50.0,
        1.0,
        [
            1.0373792856587155457842709896,
            0.287992721096514861370603084425,
            0.518689642829357772892135494802,
            0.544652198685411749465927374617,
            1.01804595086617440297509899714,
            2.03609190173234880595019799429,
        ],
    ),
    (
        0.02,
        3.1,
        1.0,
        [
            0.000960666721045298138516327094576,
            0.0480269314366662360561184649571,
            0.000480333360522649069258163547288,
            0.00128066013920449177424528102325,
            0.000640458156963974564821754354524,
            0.00128091631392794912964350870905,
        ],
    ),
    (
        0.0001,
        5.0,
        1.0,
        [
            0.0000000624999989236111285914898536116,
            0.000624999987152777957121220784517,
            0.0000000312499994618055642957449268058,
            0.0000000833333315972222506688338002445,
            0.0000000416666660069444551955280877629,
            0.0000000833333320138889103910561755258,
        ],
    ),
    (
        -0.3,
        123.4,
        1.0,
        [
            1.05272872543038091948994945643,
            -3.40318577844952094188659919225,
            0.526364362715190459744974728217,
            1.96008752014264887073653195403,
            1.02586237543206615896742193681,
            2.05172475086413231793484387362,
        ],
    ),
    (
        0.5,
        20.0,
        0.75,
        [
            1.11421606187250731794485982531,
            1.93915683496514953837598339665,
            0.578229370366866867585771577986,
            1.88870804093023233646767583089,
            1.09491848273359803144282293086,
            2.15217134312904571509396888441,
        ],
    ),
    (
        -0.9,
        7.3,
        22.7,
        [
            0.696689105993505950745903122822,
            -0.966659135831395536746242139127,
            0.247599846113192776337068112121,
            0.75882668849770637462360890985,
            0.452134010658830770683711191114,
            1.22074407945674121346031192762,
        ],
    ),
    (
        0.0001,
        5.0,
        0.7,
        [
            0.0000000624999989236111360319657139167,
            0.000624999987152778031525978442007,
            0.0000000312499994618055680159828918356,
            0.0000000833333315972222640616903436119,
            0.0000000416666661855158803443377227443,
            0.0000000833333320138889237839127858575,
        ],
    ),
    (
        1.3,
        50.0,
        1.5,
        [
            0.733521138348230731659602227705,
            0.269180400475958702877609108362,
            0.358313633880724459962648092431,
            0.41711633956917480400924755777,
            0.702979604770141879461108375204,
            1.55932024717223464198767473646,
        ],
    ),
];

#[test]
fn matches_mpmath_reference_values() {
    let mut worst = 0.0f64;
    for (alpha, lr, ca, want) in REFERENCE {
        for (loading, w) in ALL.iter().zip(want) {
            let got = extension_factor(*loading, alpha, lr, ca).unwrap();
            let e = rel(got, w);
            worst = worst.max(e);
            assert!(e < 1e-14, "{loading:?} at ({alpha}, {lr}, {ca}): {got} vs {w}, rel {e:e}");
        }
    }
    assert!(worst < 1e-14, "worst {worst:e}");
}

/// u sweep at alpha = 0.7 from tiny to large u: (L/R, C/A, [f_t, f_r, f_w, f_f, f_axis, f_tip]),
/// mpmath 50-digit evaluation by tools/derive_closed_forms.py.
#[allow(clippy::excessive_precision)]
const SWEEP: [(f64, f64, [f64; 6]); 24] = [
    (
        1.552270326957104e-08,
        1.0,
        [
            2.49999999999999957700295251554e-17,
            2.96810458031669814843986261463e-17,
            1.24999999999999978850147625777e-17,
            2.54947395761496108614146246437e-17,
            1.66666666666666638551404074905e-17,
            3.3333333333333327710280814981e-17,
        ],
    ),
    (
        0.00015522703269571042,
        1.0,
        [
            0.00000000249999999861111178505045619866,
            0.00000000296810457866775246275808734275,
            0.00000000124999999930555589252522809933,
            0.00000000254947395634022522463449944217,
            0.0000000016666666658333337825931613252,
            0.0000000033333333316666675651863226504,
        ],
    ),
    (
        0.01552270326957104,
        1.0,
        [
            0.0000249998611114583318901494300999,
            0.0000296808809088803150675388505648,
            0.0000124999305557291659450747150499,
            0.0000254946121027552418311275047157,
            0.0000166665833335317451247373107685,
            0.000033333166667063490249474621537,
        ],
    ),
    (
        0.4656810980871312,
        1.0,
        [
            0.0223877527998246191732860410637,
            0.0265796766512629785964590939316,
            0.0111938763999123095866430205318,
            0.0228422329048234709114636720301,
            0.0149326444622014168599118631525,
            0.0298652889244028337198237263049,
        ],
    ),
    (
        1.552270326957104,
        1.0,
        [
            0.236453418647927581356786722102,
            0.280727389968182296243048799193,
            0.118226709323963790678393361051,
            0.242499357455168701531996936263,
            0.158529015192103513221541299695,
            0.31705803038420702644308259939,
        ],
    ),
    (
        2.9493136212184976,
        1.0,
        [
            0.737019058314357842847409440761,
            0.875019857105418214062083419986,
            0.368509529157178921423704720381,
            0.767820975732823949033574728751,
            0.501947322269781852894441594112,
            1.00389464453956370578888318822,
        ],
    ),
    (
        3.2597676866099183,
        1.0,
        [
            0.860365729994205210170755785088,
            1.02146218557732820976820703003,
            0.430182864997102605085377892544,
            0.900904431643088721189477282072,
            0.588947920643393428107307293956,
            1.17789584128678685621461458791,
        ],
    ),
    (
        4.656810980871312,
        1.0,
        [
            1.34814054942685426048225372903,
            1.60056885586580671993091945745,
            0.674070274713427130241126864515,
            1.45772801747956802366166667243,
            0.952959997313377661066592826628,
            1.90591999462675532213318565326,
        ],
    ),
    (
        10.865892288699728,
        1.0,
        [
            0.822334349168374374440762104784,
            0.976309739327361340622198564232,
            0.411167174584187187220381052392,
            1.38611549823164116899583721148,
            0.906144771611601568910648256289,
            1.81228954322320313782129651258,
        ],
    ),
    (
        46.56810980871312,
        1.0,
        [
            1.06774821616199617628549188022,
            1.26767534840616211727302661959,
            0.533874108080998088142745940111,
            1.58006359246747224977754833479,
            1.03293438746976206873472080512,
            2.06586877493952413746944161025,
        ],
    ),
    (
        465.6810980871312,
        1.0,
        [
            1.00668775219088052343917014833,
            1.195181811290589667859300171,
            0.503343876095440261719585074167,
            1.53478207752457981709173987942,
            1.00333251946633716527356278096,
            2.00666503893267433054712556191,
        ],
    ),
    (
        15522.70326957104,
        1.0,
        [
            1.00006116192088507676476391546,
            1.18731444611768744623638551928,
            0.50003058096044253838238195773,
            1.52973112392450953711242283908,
            1.00003056143888885579321623097,
            2.00006112287777771158643246194,
        ],
    ),
    (
        1.552270326957104e-08,
        0.6,
        [
            2.49999999999999958663260223748e-17,
            2.96810458031669815806951233656e-17,
            1.24999999999999979331630111874e-17,
            2.54947395761496109672219823007e-17,
            2.12779603172208800253162348055e-17,
            3.33333333333333278486196244977e-17,
        ],
    ),
    (
        0.00015522703269571042,
        0.6,
        [
            0.00000000249999999937966072587234814032,
            0.00000000296810457958020591499631923782,
            0.00000000124999999968983036302047191472,
            0.00000000254947395739829879994517686986,
            0.0000000021277960306581909191718118692,
            0.00000000333333333305005565870569789176,
        ],
    ),
    (
        0.01552270326957104,
        0.6,
        [
            0.0000249999379654153686801771706248,
            0.0000296809721527709071507266474243,
            0.0000124999689827919813016197339147,
            0.0000254947179088532948069724525856,
            0.0000212778539276726054037485639452,
            0.0000333333050042261258933153544816,
        ],
    ),
    (
        0.4656810980871312,
        0.6,
        [
            0.0224493256936859354022707814647,
            0.0266525314661042635950858187112,
            0.0112247237231172977950571854006,
            0.0229270234127340451915443622848,
            0.0190641729778733958535591014882,
            0.0299761490591080285990025048567,
        ],
    ),
    (
        1.552270326957104,
        0.6,
        [
            0.243254951085898573375702592473,
            0.288494417916778745394023587328,
            0.121703364012709046156446159774,
            0.25189132366431013077396336801,
            0.202390445663141108879956967331,
            0.329337643571454006923760801988,
        ],
    ),
    (
        2.9493136212184976,
        0.6,
        [
            0.801317690553021361885939925494,
            0.940376902438862069000546371511,
            0.403364146370504853092569765375,
            0.857415900984749466767955204931,
            0.640824912275502034384865634746,
            1.12103635918533291508406005718,
        ],
    ),
    (
        3.2597676866099183,
        0.6,
        [
            0.947282674247988642377030025387,
            1.10628361168692182455375892935,
            0.478167016494315163954349985205,
            1.02240023151982200046677894431,
            0.751896629061592765025079023928,
            1.33674664985436140894241377968,
        ],
    ),
    (
        4.656810980871312,
        0.6,
        [
            1.55280398983453378724627913483,
            1.74898471041098496221079439825,
            0.799700279127855413402910021969,
            1.75031400763804188067089181131,
            1.2166227004039781840584707399,
            2.28846425672777411827169357139,
        ],
    ),
    (
        10.865892288699728,
        0.6,
        [
            0.948172520416697171798326734204,
            0.920034719426666674359115337522,
            0.524756942420705151198951923703,
            1.6713019582434119624069960868,
            1.15685474952053033116301791236,
            2.18515922111623713554115159909,
        ],
    ),
    (
        46.56810980871312,
        0.6,
        [
            1.23581681693698860383317445193,
            1.20919206335108752041353740764,
            0.681475178000074435499530835283,
            1.91088694738872814487350231961,
            1.31872421441246745703507821967,
            2.49840683366745334242344866098,
        ],
    ),
    (
        465.6810980871312,
        0.6,
        [
            1.16329073002637666730609857124,
            1.13366347951004533528312386377,
            0.642606255510774112523606807748,
            1.85362236219214930495996529929,
            1.28093217205091831602247420706,
            2.42353572149738305719445254608,
        ],
    ),
    (
        15522.70326957104,
        0.6,
        [
            1.15536421076485807864295069037,
            1.12532904253853754658987238626,
            0.638377846272423707803549179054,
            1.84716921030946928705045871158,
            1.2767166361382878715634941296,
            2.41509848831390579369747377274,
        ],
    ),
];

#[test]
fn accurate_for_all_u_including_tiny() {
    let mut worst = 0.0f64;
    for (lr, ca, want) in SWEEP {
        for (loading, w) in ALL.iter().zip(want) {
            let got = extension_factor(*loading, 0.7, lr, ca).unwrap();
            let e = rel(got, w);
            worst = worst.max(e);
            assert!(e < 1e-14, "{loading:?} at (0.7, {lr}, {ca}): {got} vs {w}, rel {e:e}");
        }
    }
    assert!(worst < 1e-14, "worst {worst:e}");
}

type FnCa = fn(f64, f64) -> Result<f64>;
type FnGeneral = fn(f64, f64, f64) -> Result<f64>;
type FnLeading = fn(f64) -> Result<f64>;

#[test]
fn named_functions_agree_with_dispatch() {
    let (a, lr, ca) = (0.7, 13.3, 0.8);
    let named: [(FnCa, FnGeneral, FnLeading); 6] = [
        (f_axial_flow, f_axial_flow_general, f_axial_flow_leading),
        (f_rotation, f_rotation_general, f_rotation_leading),
        (f_weight, f_weight_general, f_weight_leading),
        (f_field, f_field_general, f_field_leading),
        (f_end_force_axis, f_end_force_axis_general, f_end_force_axis_leading),
        (f_end_force_tip, f_end_force_tip_general, f_end_force_tip_leading),
    ];
    for (l, (f, fg, fl)) in ALL.iter().zip(named) {
        assert_eq!(f(a, lr).unwrap(), extension_factor(*l, a, lr, 1.0).unwrap());
        assert_eq!(fg(a, lr, ca).unwrap(), extension_factor(*l, a, lr, ca).unwrap());
        assert_eq!(fl(a).unwrap(), extension_factor_leading(*l, a, 1.0).unwrap());
    }
}

/// 30-digit values of (j, w, C_j(w), S_j(w)) from the derivation script.
#[allow(clippy::excessive_precision)]
const REMAINDERS: [(usize, f64, f64, f64); 30] = [
    (0, 1e-6, 0.999999999999500000000000041667, 0.999999999999833333333333341667),
    (0, 0.3, 0.955336489125606019642310227568, 0.985067355537798583684402485617),
    (0, 1.9, -0.32328956686350342227883369508, 0.498052677730218151836689269282),
    (0, 2.1, -0.504846104599857451620938523719, 0.411052079356606557467028244414),
    (0, 7.5, 0.346635317835025810971619336172, 0.125066663569965181059795173087),
    (0, 40.0, -0.666938061652261844384092781934, 0.0186278290119837196746927350659),
    (1, 1e-6, 0.499999999999958333333333334722, 0.166666666666658333333333333532),
    (1, 0.3, 0.496261231937710892863219693688, 0.165918271802237959062194604258),
    (1, 1.9, 0.36656220688739706988333343354, 0.139043579576116855446900479423),
    (1, 2.1, 0.341234944353709172703160662975, 0.133548281325032526651467518274),
    (1, 7.5, 0.0116153721273773189160601006903, 0.0155543704254228412256036413674),
    (1, 40.0, 0.00104183628853266365274005798871, 0.000613357606867510175203317040584),
    (2, 1e-6, 0.0416666666666652777777777778026, 0.00833333333333313492063492063768),
    (2, 0.3, 0.0415418673587678570753367367963, 0.00831549849365230671635624898246),
    (2, 1.9, 0.0369633775935188172068328438947, 0.00765182467882266238774686627238),
    (2, 2.1, 0.0360011464050546093643626614569, 0.00750983794594878458394538512316),
    (2, 7.5, 0.00868239338440218099704782043217, 0.00268644082206655689673000933865),
    (2, 40.0, 0.000311848852319667085217037463757, 0.000103783318162374472807164593516),
    (3, 1e-6, 0.00138888888888886408730158730186, 0.000198412698412695656966490299849),
    (3, 0.3, 0.0013866589766534399036658874487, 0.000198164885344740188634270565278),
    (3, 1.9, 0.00130285015876671730189302569861, 0.000188783560806280040328661235722),
    (3, 2.1, 0.00128469847202087467172426421989, 0.000186733647933004251561893018179),
    (3, 7.5, 0.000586387080573590856348779488613, 0.000100389200200298247761836871017),
    (3, 40.0, 0.0000258467611339668747384060182518, 0.00000514346875948184928782885546239),
    (4, 1e-6, 0.0000248015873015870260141093474448, 0.00000275573192239856401314734648084),
    (4, 0.3, 0.0000247768026160998358111271132182, 0.00000275347853286915626824592371767),
    (4, 1.9, 0.0000238334432471389437661670887186, 0.00000266735113751201450685636085603),
    (4, 2.1, 0.000023625944868030434731207407936, 0.00000264831076637055808084346490564),
    (4, 7.5, 0.0000142666988144941872451575004493, 0.00000174263996822044737665023693149),
    (4, 40.0, 0.000000851901329846826258844051794148, 0.000000120793268533260352131614901844),
];

#[test]
fn remainder_functions_match_mpmath() {
    for (j, w, cj, sj) in REMAINDERS {
        for sign in [1.0, -1.0] {
            let (gc, gs) = (rem_cos(j, sign * w), rem_sin(j, sign * w));
            assert!(rel(gc, cj) < 2e-15, "C_{j}({w}) = {gc} vs {cj}");
            assert!(rel(gs, sj) < 2e-15, "S_{j}({w}) = {gs} vs {sj}");
        }
    }
    // exactly at zero: the series leading term 1/(2j)!, 1/(2j+1)!
    for j in 0..5 {
        assert_eq!(rem_cos(j, 0.0), 1.0 / factorial(2 * j));
        assert_eq!(rem_sin(j, 0.0), 1.0 / factorial(2 * j + 1));
    }
}

#[test]
fn remainder_branches_continuous_at_switch() {
    for j in 1..5 {
        let w0 = remainder_switch(j);
        for kind in 0..2 {
            let off = 2 * j + kind;
            let below = remainder_series(off, w0);
            let above = if kind == 0 { rem_cos(j, w0) } else { rem_sin(j, w0) };
            assert!(rel(below, above) < 2e-15, "j={j} kind={kind}: {below} vs {above}");
        }
    }
}

type Kernel = (&'static str, fn(f64) -> f64, fn(f64) -> f64);

/// Each kernel's reduced (small-u) form and its direct formula, written out independently.
fn kernels() -> Vec<Kernel> {
    vec![
        ("k_t", k_t, |u| 0.5 - u.sin() / u + (1.0 - u.cos()) / (u * u)),
        ("k_e", k_e, |u| 1.0 - u.sin() / u),
        ("p_t", p_t, |u| {
            (2.0 * u * u - 8.0 * u * u.sin() + 2.0 * u * (2.0 * u).sin() - 16.0 * u.cos()
                + 3.0 * (2.0 * u).cos()
                + 13.0)
                / (8.0 * u * u)
        }),
        ("q_t", q_t, |u| {
            (6.0 * u * u - 8.0 * u * u.sin() - 2.0 * u * (2.0 * u).sin() + 16.0 * u.cos()
                - 7.0 * (2.0 * u).cos()
                - 9.0)
                / (8.0 * u * u)
        }),
        ("p_r", p_r, |u| {
            (-4.0 * u * u + 4.0 * u * (2.0 * u).sin() - 32.0 * u.cos() + 10.0 * (2.0 * u).cos() + 22.0)
                / (8.0 * u * u)
        }),
        ("p_w", p_w, |u| (2.0 * u * u - 4.0 * u * u.sin() - (2.0 * u).cos() + 1.0) / (4.0 * u * u)),
        ("p_e", p_e, |u| (6.0 * u - 8.0 * u.sin() + (2.0 * u).sin()) / (4.0 * u)),
        ("n_a", n_a, |u| (u * u.cos() + 2.0 * u - 3.0 * u.sin()) / (u * u)),
        ("n_t", n_t, |u| {
            (8.0 * u * u.cos() - 2.0 * u * (2.0 * u).cos() + 24.0 * u - 40.0 * u.sin()
                + 5.0 * (2.0 * u).sin())
                / (8.0 * u * u)
        }),
        ("m_a", m_a, |q| (q * q.cos() - q.sin()) / (q * q)),
        ("m_b", m_b, |q| (q * q.sin() + 2.0 * q.cos() - 2.0) / (q * q)),
        ("m_d", m_d, |q| (1.0 - q.cos() - q * q.sin()) / (q * q)),
        ("m_g", m_g, |q| (2.0 * q.sin() - q - q * q.cos()) / (q * q)),
    ]
}

#[test]
fn kernels_reduced_form_equals_direct_formula() {
    // Around the switch both forms are accurate; far above, the direct form is used anyway.
    for (name, k, direct) in kernels() {
        for u in [1.2, 1.7, 1.999, 2.0, 2.001, 2.6, 3.3] {
            for sgn in [1.0, -1.0] {
                let x = sgn * u;
                let e = rel(k(x), direct(x));
                assert!(e < 3e-14, "{name}({x}): {} vs direct {}", k(x), direct(x));
            }
        }
    }
    // the ratio kernels
    for u in [0.5, 1.9, 2.1, 7.0, -3.0] {
        assert!(rel(k_t_over_u(u), k_t(u) / u) < 1e-14);
        assert!(rel(n_a_over_u(u), n_a(u) / u) < 1e-14);
    }
}

#[test]
fn kernels_continuous_across_switch() {
    // Neighbouring floats on either side of the switch: the true values differ by ~1 ulp.
    let below_switch = f64::from_bits(KERNEL_SWITCH.to_bits() - 1);
    for (name, k, _) in kernels() {
        let below = k(below_switch);
        let above = k(KERNEL_SWITCH);
        assert!(rel(below, above) < 5e-15, "{name}: {below} vs {above}");
    }
    // and f itself across u = 2 for every loading
    let a: f64 = 0.4;
    let lr_switch = KERNEL_SWITCH / a.sin();
    let lr_lo = f64::from_bits(lr_switch.to_bits() - 2);
    let lr_hi = f64::from_bits(lr_switch.to_bits() + 2);
    assert!(lr_lo * a.sin() < KERNEL_SWITCH && lr_hi * a.sin() >= KERNEL_SWITCH);
    for l in ALL {
        for ca in [1.0, 0.6] {
            let below = extension_factor(l, a, lr_lo, ca).unwrap();
            let above = extension_factor(l, a, lr_hi, ca).unwrap();
            assert!(rel(below, above) < 5e-15, "{l:?}: {below} vs {above}");
        }
    }
}

#[test]
fn small_u_leading_taylor_terms() {
    // f ~ (leading Taylor coefficient) u^2 as alpha -> 0 at fixed L/R, from the script's series.
    let lr = 5.0;
    for alpha in [1e-3, 1e-6, 1e-9, -1e-9] {
        let (s, c) = f64::sin_cos(alpha);
        let u: f64 = lr * s;
        let u2 = u * u;
        let exp = [
            u2 / 4.0 - u2 * u2 / 72.0,
            c * lr * (u / 4.0 - u2 * u / 72.0),
            u2 / 8.0 - u2 * u2 / 144.0,
            c * (u2 / 3.0 - u2 * u2 / 60.0),
            u2 / 6.0 - u2 * u2 / 120.0,
            u2 / 3.0 - u2 * u2 / 60.0,
        ];
        for (l, e) in ALL.iter().zip(exp) {
            let f = extension_factor(*l, alpha, lr, 1.0).unwrap();
            // next Taylor term is O(u^6) relative to u^2: u^4 ~ 6e-12 at alpha = 1e-3
            assert!(rel(f, e) < 1e-11, "{l:?} alpha={alpha}: {f} vs {e}");
        }
    }
    for l in ALL {
        for ca in [1.0, 0.5] {
            assert_eq!(extension_factor(l, 0.0, 12.0, ca).unwrap(), 0.0, "{l:?}");
        }
    }
}

#[test]
fn leading_order_limits_and_rate() {
    // Along u_k = (2k + 1/2) pi (sin u = 1, cos u = 0), C = A:
    // f - lead = -D/u + O(1/u^2) with D = (2, 2 cot a, 1, 2c, 1, 2).
    for alpha in [0.3f64, -0.8, 1.2] {
        let (s, c) = alpha.sin_cos();
        let d = [2.0, 2.0 * c / s, 1.0, 2.0 * c, 1.0, 2.0];
        for (l, dk) in ALL.iter().zip(d) {
            let lead = extension_factor_leading(*l, alpha, 1.0).unwrap();
            let mut prev = f64::INFINITY;
            for k in [10.0, 100.0, 1000.0, 10000.0] {
                let u = ((2.0 * k + 0.5) * std::f64::consts::PI).copysign(s);
                let f = extension_factor(*l, alpha, u / s, 1.0).unwrap();
                let relerr = rel(f, lead);
                // relative error falls like R/L: (f - lead) u -> -D
                let scaled = (f - lead) * u.abs();
                assert!(
                    (scaled + dk).abs() <= 4.0 * dk.abs() / u.abs() + 1e-9,
                    "{l:?} a={alpha} k={k}: {scaled} vs {}",
                    -dk
                );
                assert!(relerr < prev / 5.0, "{l:?}: rel error {relerr} did not fall ~10x (prev {prev})");
                prev = relerr;
            }
        }
    }
    // C != A: relative error falls tenfold per decade of L/R on the same sequence.
    for l in ALL {
        for ca in [0.7, 22.7] {
            let alpha: f64 = 0.6;
            let s = alpha.sin();
            let lead = extension_factor_leading(l, alpha, ca).unwrap();
            let err = |k: f64| {
                let u = (2.0 * k + 0.5) * std::f64::consts::PI;
                rel(extension_factor(l, alpha, u / s, ca).unwrap(), lead)
            };
            let (e1, e2, e3) = (err(100.0), err(1000.0), err(10000.0));
            assert!(e2 / e1 > 0.05 && e2 / e1 < 0.2, "{l:?} C/A={ca}: {e1} -> {e2}");
            assert!(e3 / e2 > 0.05 && e3 / e2 < 0.2, "{l:?} C/A={ca}: {e2} -> {e3}");
        }
    }
    assert!(matches!(f_rotation_leading(0.0), Err(ClosedFormError::LeadingRotationAtZero(_))));
}

#[test]
fn invalid_inputs_are_errors() {
    assert_eq!(f_axial_flow(FRAC_PI_2, 1.0), Err(ClosedFormError::PitchAngle(FRAC_PI_2)));
    assert!(matches!(f_weight(f64::NAN, 1.0), Err(ClosedFormError::PitchAngle(_))));
    assert_eq!(
        f_field(0.3, 0.0),
        Err(ClosedFormError::Invalid(InvalidParameter {
            name: "L/R",
            value: 0.0,
            unit: "",
            requirement: "positive and finite"
        }))
    );
    assert!(f_field(0.3, f64::INFINITY).is_err());
    assert_eq!(
        f_end_force_tip_general(0.3, 4.0, 0.0),
        Err(ClosedFormError::Invalid(InvalidParameter {
            name: "C/A",
            value: 0.0,
            unit: "",
            requirement: "positive and finite"
        }))
    );
    assert_eq!(
        uniform_load_force_moment(0.3, 1.0, 2.0, [0.0; 3], 2.5),
        Err(ClosedFormError::ArcLength { s: 2.5, length: 2.0 })
    );
    assert!(uniform_load_force_moment(0.3, 1.0, 2.0, [f64::NAN, 0.0, 0.0], 1.0).is_err());
    assert!(uniform_load_extension(0.3, 1.0, 2.0, 1.0, -1.0, [0.0; 3]).is_err());
    assert!(end_force_tip_moment(0.3, -1.0, 2.0, 1.0, 0.0).is_err());
    assert!(axial_flow_load(0.3, 0.0, 1.0).is_err());
}

proptest::proptest! {
    #[test]
    fn parity_in_alpha(alpha in 1e-6f64..1.5, lr in 0.1f64..500.0, ca in 0.2f64..30.0) {
        for l in ALL {
            let p = extension_factor(l, alpha, lr, ca).unwrap();
            let m = extension_factor(l, -alpha, lr, ca).unwrap();
            // f_t, f_w, f_f, f_axis, f_tip even; f_r odd
            let want = if l == LoadKind::Rotation { -p } else { p };
            proptest::prop_assert!((m - want).abs() <= 1e-15 * p.abs(), "{:?}: {} vs {}", l, m, want);
        }
    }

    #[test]
    fn c_equals_a_relations(alpha in 1e-4f64..1.5, lr in 0.1f64..500.0) {
        let ft = f_axial_flow(alpha, lr).unwrap();
        let tan = alpha.tan();
        proptest::prop_assert!(rel(f_rotation(alpha, lr).unwrap() * tan, ft) < 1e-13);
        proptest::prop_assert!(rel(2.0 * f_weight(alpha, lr).unwrap(), ft) < 1e-15);
        let fa = f_end_force_axis(alpha, lr).unwrap();
        proptest::prop_assert!(rel(f_end_force_tip(alpha, lr).unwrap(), 2.0 * fa) < 1e-15);
        proptest::prop_assert!(rel(f_field(alpha, lr).unwrap(), 2.0 * alpha.cos() * fa) < 1e-15);
    }
}

// ----- moments and forces along s -----------------------------------------------------

#[test]
fn uniform_force_moment_match_mpmath() {
    // R = 1.3, L = 9.1, K = (0.4, -1.1, 0.7); values from the derivation script (25 digits).
    #[allow(clippy::excessive_precision)]
    let cases: [(f64, f64, Vec3, Vec3); 3] = [
        (
            0.6,
            2.5,
            [6.137791236344604790313022, 0.6577094362452173198767225, -0.7967964630897033830259729],
            [-11.79941518904655083649546, 19.86877332551995337913844, 1.51764189533619457436356],
        ),
        (
            -0.6,
            2.5,
            [-2.0660909933560100518924, -6.223725155753346489056965, 5.328953764507689408422936],
            [9.689148420237262154699288, -15.92662846241031164959513, -8.918307690970940432737594],
        ),
        (
            1e-5,
            4.0,
            [2.040110042484661953462057, -5.609959983176368527437853, 3.569999999599831288495859],
            [14.3053639421880819305496, 5.202374143034989819453665, -1.870705886683287880791132e-9],
        ),
    ];
    for (alpha, s, fw, mw) in cases {
        let (f, m) = uniform_load_force_moment(alpha, 1.3, 9.1, [0.4, -1.1, 0.7], s).unwrap();
        for i in 0..3 {
            assert!(rel(f[i], fw[i]) < 1e-14, "F{} at alpha={alpha}: {} vs {}", i + 1, f[i], fw[i]);
            assert!(rel(m[i], mw[i]) < 1e-14, "M{} at alpha={alpha}: {} vs {}", i + 1, m[i], mw[i]);
        }
    }
}

#[test]
fn uniform_moment_equals_printed_a31_a36_with_signed_sigma() {
    // Printed (A31)-(A36), K1 = 0, sigma = sin(a)/R signed, moderate q (no cancellation).
    let (r, len, k2, k3) = (0.8, 7.0, 0.9, -0.4);
    for alpha in [0.7f64, -0.7, 1.1, -0.25] {
        let (sa, c) = alpha.sin_cos();
        let sig = sa / r;
        let (kap, tau) = (sa * sa / r, sa * c / r);
        let kphi = -k2 * c + k3 * sa;
        let kz = k2 * sa + k3 * c;
        for s in [0.0, 1.3, 4.4, 6.9] {
            let l = len - s;
            let (sq, cq) = (sig * l).sin_cos();
            let pf = [
                kphi / sig * (1.0 - cq),
                kz * kap / sig * l - kphi * tau / (sig * sig) * sq,
                kz * tau / sig * l + kphi * kap / (sig * sig) * sq,
            ];
            let pm = [
                -(tau * kphi + kap * kz) * (1.0 - cq) / sig.powi(3) + tau * kphi * l * sq / (sig * sig),
                kap * (kap * kphi - tau * kz) * l / sig.powi(3)
                    + (kap * tau * kz + (tau * tau - kap * kap) * kphi) * sq / sig.powi(4)
                    - tau * tau * kphi * l * cq / sig.powi(3),
                kap * (tau * kphi + kap * kz) * l / sig.powi(3)
                    - (2.0 * kap * tau * kphi + kap * kap * kz) * sq / sig.powi(4)
                    + kap * tau * kphi * l * cq / sig.powi(3),
            ];
            let (f, m) = uniform_load_force_moment(alpha, r, len, [0.0, k2, k3], s).unwrap();
            for i in 0..3 {
                assert!((f[i] - pf[i]).abs() < 1e-12 * (1.0 + pf[i].abs()), "A3{} a={alpha} s={s}", i + 1);
                assert!((m[i] - pm[i]).abs() < 1e-11 * (1.0 + pm[i].abs()), "A3{} a={alpha} s={s}", i + 4);
            }
        }
    }
}

#[test]
fn uniform_extension_reproduces_flow_and_weight_factors() {
    let (r, len, a_bend) = (0.22e-6, 11.0e-6, 3.0e-24);
    for (alpha, ca) in [(0.52, 1.0), (-0.9, 0.7), (1.2, 22.7), (1e-7, 1.3)] {
        let c_tw = ca * a_bend;
        let lr = len / r;
        let zeta = 1.7e-3;
        let (v, omega, w) = (1.3e-5, 600.0, 2.0e-9);
        let ka = axial_flow_load(alpha, zeta, v).unwrap();
        let kr = rotation_load(alpha, r, zeta, omega).unwrap();
        let kw = weight_load(alpha, w).unwrap();
        let dz = |k| uniform_load_extension(alpha, r, len, a_bend, c_tw, k).unwrap();
        let ft = dz(ka) * a_bend / (zeta * v * r * r * len * len);
        let fr = dz(kr) * a_bend / (zeta * omega * r.powi(3) * len * len);
        let fw = dz(kw) * a_bend / (w * r * r * len * len);
        assert!(rel(ft, f_axial_flow_general(alpha, lr, ca).unwrap()) < 1e-13, "f_t at {alpha}");
        assert!(rel(fr, f_rotation_general(alpha, lr, ca).unwrap()) < 1e-13, "f_r at {alpha}");
        assert!(rel(fw, f_weight_general(alpha, lr, ca).unwrap()) < 1e-13, "f_w at {alpha}");
    }
    // tangential load: no extension for C = A
    let dz_t = uniform_load_extension(0.5, 1.0, 10.0, 1.0, 1.0, [0.0, 0.0, 1.0]).unwrap();
    assert!(dz_t.abs() < 1e-14);
}

#[test]
fn end_and_field_moments() {
    let (r, len, f) = (0.7, 5.0, 1.9);
    for alpha in [0.4f64, -1.0] {
        let (sa, c) = alpha.sin_cos();
        let sig = sa / r;
        for s in [0.0, 2.2, 5.0] {
            let m = end_force_tip_moment(alpha, r, len, f, s).unwrap();
            let x = sig * (s - len);
            // corrected A19-A21
            let want = [r * f * x.sin(), r * f * c * (x.cos() - 1.0), r * f * sa * (1.0 - x.cos())];
            for i in 0..3 {
                assert!((m[i] - want[i]).abs() < 1e-14 * r * f, "tip M{} a={alpha} s={s}", i + 1);
            }
            let chi = 0.3;
            let mf = field_moment(alpha, r, len, chi, s).unwrap();
            let mt = end_force_tip_moment(alpha, r, len, chi * c, s).unwrap();
            assert_eq!(mf, mt);
            // printed A38, A39 right; A40 x cos(a)
            let a40 = r * chi * (sa * sa / r / sig) * (1.0 - x.cos()) * c;
            assert!((mf[2] - a40).abs() < 1e-14);
        }
        let ma = end_force_axis_moment(alpha, r, f).unwrap();
        assert_eq!(ma, [0.0, -r * f * c, r * f * sa]);
    }
    let n = field_torque_density(0.5, 2.0).unwrap();
    let (sa, c) = 0.5f64.sin_cos();
    assert_eq!(n, [-2.0 * sa * c, 0.0, 0.0]);
}

// ----- independent check: RK4 integration of the lab-frame ODEs ------------------------

/// Lab-frame geometry: (t, n, b, r) at s for R = 1.
fn frame(sa: f64, c: f64, s: f64) -> (Vec3, Vec3, Vec3, Vec3) {
    let (sp, cp) = (sa * s).sin_cos();
    let t = [-sa * sp, sa * cp, c];
    let n = [-cp, -sp, 0.0];
    let b = [c * sp, -c * cp, sa];
    let r = [cp, sp, c * s];
    (t, n, b, r)
}

#[derive(Clone, Copy)]
enum OdeLoad {
    LoadKind(LoadKind),
    /// Frame-constant K = (K1, K2, K3).
    Frame(Vec3),
}

/// Integrates, backwards from s = L (tau = L - s), the linear lab-frame system
/// F' = -K, M' = -t x F - N, Theta = Int_s^L theta', Q = Int_s^L Theta x t, with
/// theta' = M/A + (1/C - 1/A)(M.t) t; then dr(L) = Theta(0) x (r(L) - r(0)) - Q(0).
/// Loads are built from Eq. (9) and Eq. (22) directly. R = A = 1; returns dz(L) and the
/// frame components of M at s = L/4, L/2, 3L/4.
fn rk4_dz(alpha: f64, lr: f64, ca: f64, load: OdeLoad, steps: usize) -> (f64, [Vec3; 3]) {
    let (sa, c) = alpha.sin_cos();
    let len = lr;
    let ez = [0.0, 0.0, 1.0];
    let loads = |s: f64| -> (Vec3, Vec3) {
        let (t, n, b, r) = frame(sa, c, s);
        let rft = |vel: Vec3| {
            let tv = dot(t, vel);
            add(scale(-2.0, sub(vel, scale(tv, t))), scale(-tv, t))
        };
        match load {
            OdeLoad::LoadKind(LoadKind::AxialFlow) => (rft([0.0, 0.0, -1.0]), [0.0; 3]),
            OdeLoad::LoadKind(LoadKind::Rotation) => (rft(cross(ez, r)), [0.0; 3]),
            OdeLoad::LoadKind(LoadKind::Weight) => (ez, [0.0; 3]),
            OdeLoad::LoadKind(LoadKind::Field) => ([0.0; 3], scale(dot(t, ez), cross(t, ez))),
            OdeLoad::LoadKind(_) => ([0.0; 3], [0.0; 3]),
            OdeLoad::Frame(k) => (add(add(scale(k[0], n), scale(k[1], b)), scale(k[2], t)), [0.0; 3]),
        }
    };
    let (_, _, _, r_l) = frame(sa, c, len);
    let (_, _, _, r_0) = frame(sa, c, 0.0);
    let (f_l, m_l) = match load {
        OdeLoad::LoadKind(LoadKind::EndForceTip) => (ez, [0.0; 3]),
        OdeLoad::LoadKind(LoadKind::EndForceAxis) => (ez, cross([-r_l[0], -r_l[1], 0.0], ez)),
        _ => ([0.0; 3], [0.0; 3]),
    };
    let rhs = |tau: f64, y: &[f64; 12]| -> [f64; 12] {
        let s = len - tau;
        let (t, _, _, _) = frame(sa, c, s);
        let (k, n) = loads(s);
        let f = [y[0], y[1], y[2]];
        let m = [y[3], y[4], y[5]];
        let th = [y[6], y[7], y[8]];
        let dm = add(cross(t, f), n);
        let dth = add(m, scale((1.0 / ca - 1.0) * dot(m, t), t));
        let dq = cross(th, t);
        [k[0], k[1], k[2], dm[0], dm[1], dm[2], dth[0], dth[1], dth[2], dq[0], dq[1], dq[2]]
    };
    let mut y = [0.0; 12];
    y[..3].copy_from_slice(&f_l);
    y[3..6].copy_from_slice(&m_l);
    let h = len / steps as f64;
    let mut samples = [[0.0; 3]; 3];
    for i in 0..steps {
        let tau = i as f64 * h;
        let k1 = rhs(tau, &y);
        let mut tmp = y;
        for j in 0..12 {
            tmp[j] = y[j] + 0.5 * h * k1[j];
        }
        let k2 = rhs(tau + 0.5 * h, &tmp);
        for j in 0..12 {
            tmp[j] = y[j] + 0.5 * h * k2[j];
        }
        let k3 = rhs(tau + 0.5 * h, &tmp);
        for j in 0..12 {
            tmp[j] = y[j] + h * k3[j];
        }
        let k4 = rhs(tau + h, &tmp);
        for j in 0..12 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        let done = i + 1;
        for (q, sample) in samples.iter_mut().enumerate() {
            if done * 4 == (3 - q) * steps {
                // tau = (3-q) L/4  <=>  s = (q+1) L/4
                let s = len - done as f64 * h;
                let (t, n, b, _) = frame(sa, c, s);
                let m = [y[3], y[4], y[5]];
                *sample = [dot(m, n), dot(m, b), dot(m, t)];
            }
        }
    }
    let th0 = [y[6], y[7], y[8]];
    let q0 = [y[9], y[10], y[11]];
    let dr = sub(cross(th0, sub(r_l, r_0)), q0);
    (dr[2], samples)
}

fn richardson(alpha: f64, lr: f64, ca: f64, load: OdeLoad) -> (f64, [Vec3; 3]) {
    let n = 4000;
    let (d1, m1) = rk4_dz(alpha, lr, ca, load, n);
    let (d2, m2) = rk4_dz(alpha, lr, ca, load, 2 * n);
    let mut m = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            m[i][j] = (16.0 * m2[i][j] - m1[i][j]) / 15.0;
        }
    }
    ((16.0 * d2 - d1) / 15.0, m)
}

#[test]
fn rk4_lab_frame_ode_matches_closed_forms() {
    for (alpha, lr, ca) in [(0.5, 20.0, 1.0), (-0.9, 7.3, 1.0), (0.5, 20.0, 0.75), (1.1, 9.7, 3.0)] {
        for l in ALL {
            let (dz, _) = richardson(alpha, lr, ca, OdeLoad::LoadKind(l));
            let norm = match l {
                LoadKind::AxialFlow | LoadKind::Rotation | LoadKind::Weight => lr * lr,
                _ => lr,
            };
            let f_num = dz / norm;
            let f = extension_factor(l, alpha, lr, ca).unwrap();
            assert!(rel(f_num, f) < 1e-9, "{l:?} at ({alpha}, {lr}, {ca}): RK4 {f_num} vs closed {f}");
        }
    }
}

#[test]
fn rk4_lab_frame_ode_matches_uniform_load_solution() {
    let k = [0.6, -0.8, 1.1];
    for (alpha, lr, ca) in [(0.45, 12.5, 1.0), (-1.0, 6.1, 0.6)] {
        let (dz_num, m_num) = richardson(alpha, lr, ca, OdeLoad::Frame(k));
        let dz = uniform_load_extension(alpha, 1.0, lr, 1.0, ca, k).unwrap();
        assert!(rel(dz_num, dz) < 1e-9, "dz at ({alpha}, {lr}, {ca}): {dz_num} vs {dz}");
        for (q, mn) in m_num.iter().enumerate() {
            let s = (q + 1) as f64 * lr / 4.0;
            let (_, m) = uniform_load_force_moment(alpha, 1.0, lr, k, s).unwrap();
            let scale = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
            for i in 0..3 {
                assert!((mn[i] - m[i]).abs() < 1e-9 * scale, "M{} at s={s}: {} vs {}", i + 1, mn[i], m[i]);
            }
        }
    }
    // the end-force and field moments too
    let (alpha, lr) = (0.8, 9.0);
    for (l, mfun) in [
        (LoadKind::EndForceTip, end_force_tip_moment as fn(f64, f64, f64, f64, f64) -> Result<Vec3>),
        (LoadKind::Field, field_moment),
    ] {
        let (_, m_num) = richardson(alpha, lr, 1.0, OdeLoad::LoadKind(l));
        for (q, mn) in m_num.iter().enumerate() {
            let s = (q + 1) as f64 * lr / 4.0;
            let m = mfun(alpha, 1.0, lr, 1.0, s).unwrap();
            for i in 0..3 {
                assert!((mn[i] - m[i]).abs() < 1e-10, "{l:?} M{} at s={s}: {} vs {}", i + 1, mn[i], m[i]);
            }
        }
    }
}
