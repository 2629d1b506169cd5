" htnc domain and problem files.
autocmd BufRead,BufNewFile *.htn setfiletype htn
